#pragma once
// Looking at a study's store without SQL: `hca runs`, `hca show`, `hca export --series`, and the
// lookup of a study's store that works from the study file alone (its base scene need not exist).
#include <fstream>
#include <string>
#include <vector>

namespace hca::sweep {

// [study] name of a study file ([calibrate] name of a calibration file), else its stem: read from
// the file's TOML alone (the base scene and the factors are not read). Throws InputError for a
// missing file or a TOML syntax error.
std::string study_name_of(const std::string& study_file);
// True for a calibration file (a [calibrate] table, docs/calibrate.md); same errors.
bool is_calibration_file(const std::string& file);

// The store named by `source` (a STUDY.toml: results/<name>/study.sqlite; else the database
// itself), or `db` when given. Throws InputError when neither is given.
std::string store_of(const std::string& source, const std::string& db);

// Opens `out` for writing, creating its folder; a folder given as the file, a folder that cannot
// be created or a file that cannot be written is bad input (InputError naming `option` and the path).
void open_output_file(std::ofstream& file, const std::string& out, const std::string& option);

// `hca runs`: one line per run (point, run id, status, swept columns, strength).
int list_runs(const std::string& source, const std::string& db);
// `hca show RUN_ID|DIR`: a run's resolved scene, outcomes, stage list and its files. A run id (or
// a unique prefix of one) is looked up in `db`, else in the store of `source`, else in the stores
// under results/.
int show_run(const std::string& target, const std::string& source, const std::string& db);
// `hca export --series RUN_ID`: the run's stored time series as CSV ("" or "-" = stdout).
int export_series(const std::string& run, const std::string& source, const std::string& db,
                  const std::string& out);

}  // namespace hca::sweep
