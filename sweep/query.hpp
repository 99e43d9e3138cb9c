#pragma once
// Reading a study's results store without SQL: what `hca report`, `hca fit STUDY` and `hca plot
// STUDY` (app/) need of it. Every function reads one open Store (either mode; nothing here writes)
// and returns plain values; the SQL behind them is in sweep/query.cpp, next to the schema
// (docs/sweep.md sec. 4). Unless said otherwise a function throws std::runtime_error ("results
// store: ...") when SQLite fails, e.g. on a store of an older schema that lacks the table read.
//
// Two sets of runs are read. The `results` view's runs: one row per distinct run of the design, at
// its first point, ordered by point (its `status` is the run's). The `runs` table's runs: every
// run the store holds, including any that a study that shrank no longer has at a point.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "sweep/store.hpp"

namespace hca::sweep {

// Which runs of the `results` view a function reads: all of them, or those with status "ok".
enum class RunSelection { all, ok };

// One value of the `results` view as SQLite holds it: NULL, an integer, a real or a text (a BLOB,
// which the store never writes, reads as NULL).
struct Cell {
  std::variant<std::monostate, std::int64_t, double, std::string> value;
  bool is_null() const { return value.index() == 0; }
  bool is_number() const { return value.index() == 1 || value.index() == 2; }
  bool is_text() const { return value.index() == 3; }
  // The number as a double (an integer converted); NaN for NULL or text.
  double number() const;
  // The number as an integer (a real truncated toward zero); 0 for NULL or text.
  std::int64_t integer() const;
  // The text; "" for NULL or a number.
  const std::string& text() const;
};

// The `results` view: its columns in order (point, run_id, status, the swept columns named as the
// keys, the outcome names sorted, message, and from schema 4 status_class) and its rows, ordered by
// point.
struct ResultsView {
  std::vector<std::string> columns;
  std::vector<std::vector<Cell>> rows;  // rows[i][c]: the value of columns[c]
};
// The `results` view (docs/sweep.md sec. 4), all rows or those with status "ok", ordered by point.
ResultsView results_view(const Store& store, RunSelection which = RunSelection::all);

// A run of the `results` view with its resolved scene.
struct StoredRun {
  std::int64_t point = 0;  // the first point of the design that holds the run
  std::string run_id, status;
  std::string message;     // "" when none (NULL) was stored
  std::string kind;        // the resolved scene's `scene.kind` (the protocol's name); "" when absent
  nlohmann::json scene;    // the resolved scene (key -> value); a discarded value if not valid JSON
};
// The runs of the `results` view (all, or those with status "ok"), ordered by point.
std::vector<StoredRun> study_runs(const Store& store, RunSelection which = RunSelection::all);

// Runs by status in the `results` view (one count per distinct run), sorted by status.
std::map<std::string, std::int64_t> status_counts(const Store& store);

// Totals over the `runs` table's runs with status "ok": their wall times summed (runs.wall_s; 0 when
// there is none), the span from the earliest start to the latest end in seconds (0 when none), and
// the largest model and code versions (nullopt when none is stored).
struct RunTotals {
  double wall_s_sum = 0;
  double span_s = 0;
  std::optional<std::string> model_version, code_version;
};
RunTotals ok_run_totals(const Store& store);

// The number of sweep sessions recorded (the `sessions` table).
std::int64_t session_count(const Store& store);

// The runs of the `results` view that did not end ok (status other than ok, pending and running),
// grouped by (status, message): how many, and the smallest and largest point of the group, in the
// order SQLite groups them (by status, then message). A NULL message reads as "" (and is a group
// of its own).
struct FailureGroup {
  std::string status, message;
  std::int64_t count = 0, first_point = 0, last_point = 0;
};
std::vector<FailureGroup> failure_groups(const Store& store);

// The smallest and largest value of a resolved scene key over the `runs` table's runs with status
// "ok" (and, when `kind` is given, whose `scene.kind` is that kind). A run whose scene lacks the key
// counts as `absent` when that is given, else it is left out. nullopt where there is no value.
struct KeyExtremes {
  std::optional<double> min, max;
};
KeyExtremes scene_key_extremes(const Store& store, const std::string& key,
                               std::optional<double> absent = std::nullopt,
                               std::optional<std::string> kind = std::nullopt);

// A run's probe profile at one moment (the `profiles` table, schema version 3): the label ("peak",
// "strain_0.001", ...), the protocol's reading then (strain, stress), the coordinate's name ("x_m",
// "y_m") and the values along the line by index. A NULL number (SQLite stores NaN as NULL) reads 0.
struct StoredProfile {
  std::string label, coordinate;
  double strain = 0, stress = 0;
  std::vector<double> position, pore_pressure, sigma_mean;
};
// The profiles of a run, ordered by label (byte order), each along its index; none for an unknown
// run or one without profiles. Throws on a store of schema version < 3 (no `profiles` table).
std::vector<StoredProfile> run_profiles(const Store& store, const std::string& run_id);

// The run id at a point of the design; nullopt for a point the design does not have.
std::optional<std::string> run_at_point(const Store& store, std::int64_t point);

// A finished run's scalar outcomes (the `outcomes` table), name -> value (NaN for NULL), by name;
// empty for an unknown or unfinished run.
std::map<std::string, double> run_outcomes(const Store& store, const std::string& run_id);

// A finished run's time series (the `series` table): column name -> values in row order (NaN for
// NULL), by name; empty for an unknown or unfinished run or a study that stores no series.
std::map<std::string, std::vector<double>> run_series(const Store& store, const std::string& run_id);

}  // namespace hca::sweep
