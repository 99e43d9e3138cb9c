#pragma once
// A study file (TOML): a base scene, factors multiplied together, derived settings and sweep
// settings. See docs/sweep.md for the format. read_study() validates everything at the edge and
// throws hca::InputError with file:line:col, the key and the fix; it writes nothing.
#include <map>
#include <string>
#include <vector>

#include "engine/params.hpp"
#include "sweep/expr.hpp"

namespace toml {
inline namespace v3 {
class table;
class node;
}
}  // namespace toml

namespace hca::sweep {

// The one rule for a study's name, explicit ([study] name) or the file's stem: a valid file name
// (it names results/<name>/). "" when `name` is allowed, else why not; kStudyNameRule says what is.
std::string study_name_problem(const std::string& name);
extern const char* const kStudyNameRule;


// One value a factor level gives to one key (a scene key or a study variable).
struct Assign {
  std::string key;
  ParamValue value;
  SourceLoc where;
};
using Level = std::vector<Assign>;

// A factor: its kind, the keys it sets and its levels (already expanded: a grid's values, a
// sample's points, ...). Factors multiply: the design is the Cartesian product of their levels.
struct Factor {
  std::string kind;  // grid | zip | points | lhs | sobol | replicates
  std::vector<std::string> keys;
  std::vector<Level> levels;
  SourceLoc where;
};

// "key = expression": the key's value is computed per point from other keys and variables.
struct Derived {
  std::string key;
  Expr expr;
  SourceLoc where;
};

struct Study {
  std::string name;         // [study] name, default the file's stem
  std::string description;
  std::string file;         // the study file as given
  std::string text;         // its text (stored in the database)
  std::string base_file;    // "" for an inline [base]
  ParamSet base;            // the base scene as the user gave it
  std::vector<Factor> factors;
  std::vector<Derived> derived;                   // in evaluation (dependency) order
  std::map<std::string, std::string> variables;   // study variable -> doc
  // sweep settings ([study] table)
  std::string policy = "continue";  // continue | abort | retry
  int retries = 0;                  // policy retry: extra attempts of a failed run
  std::vector<double> snapshot_strains;  // HDF5 fields at these axial strains and at the end
  bool fields = false;              // write HDF5 fields per run (default: snapshot_strains given)
  bool series = true;               // store each run's time series in the database

  // Swept columns of the results view: factor keys in file order, then derived keys.
  std::vector<std::string> columns() const;
  bool is_variable(const std::string& key) const { return variables.count(key) != 0; }
};

Study read_study(const std::string& path);
// One line per key that the base scene sets and a factor sweeps (the factor's levels win):
// "KEY: set in the base scene at FILE:LINE:COL and swept by the grid factor at FILE:LINE:COL ...".
// A replicates factor is left out (it starts from the base's scene.seed by design).
std::vector<std::string> base_keys_swept(const Study& st);

// Helpers shared by the factor readers.
SourceLoc loc_of(const toml::node& n, const std::string& file);
// Flattens nested TOML tables into dotted keys ({solid = {porosity = x}} -> "solid.porosity").
void flatten(const toml::table& t, const std::string& prefix,
             std::vector<std::pair<std::string, const toml::node*>>& out);
// A TOML scalar as a value for `key` (a registered scene key or a variable); validated.
ParamValue value_for(const Study& st, const std::string& key, const toml::node& n,
                     const std::string& file);
// Checks that `key` is a scene key or a declared variable (InputError otherwise).
void check_key(const Study& st, const std::string& key, const SourceLoc& where);

// Reads one [[factor]] table (factors.cpp).
Factor read_factor(const Study& st, const toml::table& t, const std::string& file,
                   const std::string& study_dir);

}  // namespace hca::sweep
