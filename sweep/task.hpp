#pragma once
// One unit of work of a sweep (a distinct run of a point) and what running it gives back. Results
// travel as JSON between MPI ranks.
#include <nlohmann/json.hpp>
#include <string>

#include "engine/protocol.hpp"
#include "engine/run.hpp"

namespace hca::sweep {

struct Task {
  std::size_t point = 0;  // index of the run's first point in the design
  std::string run_id;
  int attempt = 1;
  // The point's swept values, sent along to MPI workers that cannot know the design (a
  // calibration's grows as it runs); null for a sweep, whose workers expand the study themselves.
  nlohmann::json values;
};

struct TaskResult {
  Task task;
  std::string status;   // engine status, or "error" when the run threw
  std::string message;
  nlohmann::json outcomes = nlohmann::json::object();
  nlohmann::json derived = nlohmann::json::object();  // the run's derived numerics (summary.json "derived")
  Series series;
  std::vector<ProbeProfile> profiles;  // the run's probe profiles (engine RunResult::profiles)
  double wall_s = 0;        // wall time of the whole task (set-up, run, fields)
  std::string fields_file;  // HDF5 file written (relative to the results dir), "" if none
  std::string worker;       // "host:pid/thread" or "host:pid/rank N"
  nlohmann::json provenance = nlohmann::json::object();
};

// Finished runs (status class finished or not_fitted: engine/protocol.hpp) are skipped on resume;
// failed runs too unless --rerun-failed. A status is read by its class, never by its name.
inline bool is_finished(const std::string& s) {
  const auto c = status_class(s);
  return c && *c != StatusClass::failed;
}
// Named failures: the run ended, but its numbers are no result (fits select status ok).
inline bool is_failed(const std::string& s) {
  const auto c = status_class(s);
  return c && *c == StatusClass::failed;
}
// SQL: the class of the status in `column` (CASE ... END, NULL for pending and running), and a
// rank of how much a run holds (finished or not fitted 3, failed 2, running 1, else 0) for merges.
std::string status_class_sql(const std::string& column);
std::string status_rank_sql(const std::string& column);
// SQL: ('a', 'b', ...), the statuses of one class.
std::string statuses_sql(StatusClass c);

nlohmann::json to_json(const TaskResult& r);
TaskResult result_from_json(const nlohmann::json& j);

}  // namespace hca::sweep
