#pragma once
// Parameters of a scene: the registry of every key the engine accepts (names, types, units,
// ranges), a flat key→value set read from a TOML scene file or `--set key=value`, and the errors
// raised at that edge. Names follow ../shared/spec/parameters.md (a contract) and are SI.
//
// Contract:
//   * read_scene_file / read_scene_table reject unknown keys, wrong types and out-of-range values
//     with an InputError that names file, line, column, key, value and what is allowed;
//   * apply_override parses "key=value" with the registered type of `key`;
//   * nothing here fills defaults: resolve_scene (scene.hpp) does, so a ParamSet holds exactly
//     what the user said.
#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace toml {
inline namespace v3 {
class table;
}
}  // namespace toml

namespace hca {

struct SourceLoc {
  std::string file;  // "" for values that did not come from a file
  int line = 0;
  int column = 0;
  std::string str() const;  // "file:line:col" or "<origin>"
};

// A clear message for bad input, raised at the edge (file, line, key, value, what is allowed).
class InputError : public std::runtime_error {
 public:
  InputError(const SourceLoc& where, std::string key, std::string value, std::string problem,
             std::string allowed);
  const SourceLoc where;
  const std::string key, value, problem, allowed;
};

// real_list: ascending positive numbers (a TOML array, or a,b,c with --set), held as the canonical
// text "a,b,c" (parse_real_list reads it back)
enum class ParamType { real, integer, boolean, text, real_list };
using ParamValue = std::variant<bool, std::int64_t, double, std::string>;
std::string to_string(const ParamValue& v);

// A range that other keys narrow: resolve_scene (or the kind's resolver) enforces it, not
// ParamSet::set. The range it gives in one setting of the other keys: their defaults (`when`
// empty, with a [fluid] table), or the defaults with `sets` applied ("key=value" overrides; a
// setting that names scene.kind is a scene of that kind), or a dry scene (`dry`: no [fluid]
// table). The bounds are rounded to 4 significant digits; tests/engine/test_param_ranges.cpp
// checks each against resolve_scene.
struct RangeCase {
  std::string when;               // how the setting reads in `allowed_text()` ("" = the defaults)
  std::vector<std::string> sets;  // its overrides
  bool dry = false;               // without a [fluid] table
  double lo = 0, hi = 0;          // the range there, the ends open or closed
  bool lo_open = false, hi_open = false;
};

// One registered key.
struct ParamSpec {
  std::string key;       // "table.snake_case"
  ParamType type = ParamType::real;
  std::string unit;      // SI unit, "-" for dimensionless, "" for text/bool
  std::string doc;
  double lo = 0, hi = 0;          // allowed closed range for numbers (if has_range)
  bool has_range = false;
  bool lo_open = false;           // range is (lo, hi] instead of [lo, hi]
  std::vector<std::string> choices;  // allowed values for text keys
  bool identity = true;           // enters the run id (physics/numerics); false for output keys
  // A key added after the first published model whose value here reproduces the earlier physics
  // (JSON text, e.g. "\"effective\"" or "0.0"): at that value it is left out of the run id, so
  // stored studies keep their ids; any other value enters it. Empty: always enters.
  std::string identity_neutral;
  // The scene kind that owns the key ("" for the keys every kind reads): set by the registry for
  // the keys a kind registers (ProtocolSpec::add_keys); a scene of another kind refuses it.
  std::string kind;
  // What narrows the range beyond [lo, hi] (a rule on other keys, or when the key is refused), and
  // the range it gives in named settings; both shown by `allowed_text()`.
  std::string range_rule;
  std::vector<RangeCase> range_cases;
  std::string allowed_text() const;
};

const std::vector<ParamSpec>& param_specs();

// Builders of registry entries (engine/param_registry.cpp), for the registry and for a kind's own
// keys (ProtocolSpec::add_keys).
namespace keys {
ParamSpec real(std::string key, std::string unit, double lo, double hi, bool lo_open, std::string doc);
ParamSpec positive(std::string key, std::string unit, std::string doc);  // (0, inf)
ParamSpec nonneg(std::string key, std::string unit, std::string doc);    // [0, inf)
ParamSpec integer(std::string key, double lo, double hi, std::string doc, bool identity = true);
ParamSpec text(std::string key, std::vector<std::string> choices, std::string doc, bool identity = true);
ParamSpec boolean(std::string key, std::string doc, bool identity = true);
// A range that other keys narrow, on the last key of `registry` (ParamSpec::range_rule, range_cases).
void narrow(std::vector<ParamSpec>& registry, std::string rule, std::vector<RangeCase> cases = {});
RangeCase at(std::string when, std::vector<std::string> sets, double lo, double hi, bool lo_open,
             bool hi_open, bool dry = false);
// The material keys of a table ("solid", or a kind's own material table).
void add_material(std::vector<ParamSpec>& registry, const std::string& table);
}  // namespace keys
const ParamSpec* find_param_spec(std::string_view key);

struct Param {
  ParamValue value;
  SourceLoc where;
};

// What the user said: key → value with its source location. Keys are validated on insertion.
class ParamSet {
 public:
  // Validates key, type and range against the registry; throws InputError.
  void set(const std::string& key, ParamValue value, const SourceLoc& where);
  bool has(const std::string& key) const { return values_.count(key) != 0; }
  const Param* find(const std::string& key) const;
  const std::map<std::string, Param>& values() const { return values_; }
  bool has_table(const std::string& prefix) const;  // any key "prefix.*" present
  void mark_table(const std::string& prefix) { tables_.push_back(prefix); }
  std::string file;  // the scene file, for messages

 private:
  std::map<std::string, Param> values_;
  std::vector<std::string> tables_;  // tables present even if empty (e.g. "[fluid]")
};

ParamSet read_scene_file(const std::string& path);
// Reads a parsed TOML table (a scene file, or a study's inline base scene) into `into`.
void read_scene_table(const toml::table& table, const std::string& file, ParamSet& into);
// "key=value" from the command line or a study; value parsed by the key's registered type.
void apply_override(ParamSet& set, std::string_view assignment, const std::string& origin);
// Parses `text` as a value of the key's registered type (numbers accept 1e-3, 1_000 is refused).
ParamValue parse_value(const ParamSpec& spec, std::string_view text, const SourceLoc& where);
// The numbers of a real_list value's canonical text ("" is the empty list).
std::vector<double> parse_real_list(const std::string& canonical);

}  // namespace hca
