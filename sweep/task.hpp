#pragma once
// One unit of work of a sweep (a distinct run of a point) and what running it gives back. Results
// travel as JSON between MPI ranks.
#include <nlohmann/json.hpp>
#include <string>

#include "engine/run.hpp"

namespace hca::sweep {

struct Task {
  std::size_t point = 0;  // index of the run's first point in the design
  std::string run_id;
  int attempt = 1;
};

struct TaskResult {
  Task task;
  std::string status;   // engine status, or "error" when the run threw
  std::string message;
  nlohmann::json outcomes = nlohmann::json::object();
  Series series;
  std::vector<ProbeProfile> profiles;  // the run's probe profiles (engine RunResult::profiles)
  double wall_s = 0;        // wall time of the whole task (set-up, run, fields)
  std::string fields_file;  // HDF5 file written (relative to the results dir), "" if none
  std::string worker;       // "host:pid/thread" or "host:pid/rank N"
  nlohmann::json provenance = nlohmann::json::object();
};

// Finished runs are skipped on resume; failed runs too unless --rerun-failed.
inline bool is_finished(const std::string& s) {
  return s == "ok" || s == "max_strain" || s == "max_steps" || s == "max_time";
}
// Named failures: the run ended, but its numbers are no result (fits select status ok).
inline bool is_failed(const std::string& s) {
  return s == "timeout" || s == "unstable" || s == "error" || s == "fluid_unconverged" ||
         s == "stage1_failure";
}

nlohmann::json to_json(const TaskResult& r);
TaskResult result_from_json(const nlohmann::json& j);

}  // namespace hca::sweep
