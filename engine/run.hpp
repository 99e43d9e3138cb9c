#pragma once
// Running a scene to its end: the loading loop, stop criteria, series, outcomes and the run
// record (summary.json, series.csv).
//
// Contract: run_scene never throws for physics trouble. A run that goes unstable (non-finite
// state), exceeds its wall-time limit or reaches its limits ends with a status, and its outcomes
// say so; only bad input (InputError) and I/O failures throw.
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/protocol.hpp"
#include "engine/scene.hpp"
#include "engine/snapshot.hpp"

namespace hca {

class Simulation;

struct Series {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
};

struct RunOptions {
  std::filesystem::path out_dir;  // empty: write nothing
  bool print_stages = false;      // print the stage list and derived numerics to stderr
  // Called with the element fields at each requested strain (the protocol's reading, ascending)
  // and once at the end.
  std::vector<double> snapshot_strains;
  std::function<void(FieldSnapshot)> on_snapshot;
  // Also a snapshot labelled "peak": the state the first time the stress has fallen 0.1% below
  // its running peak (a higher peak later replaces it), handed over at the end of the run.
  bool snapshot_at_peak = false;
  // Called about every `progress_every_s` of wall time with the run's progress.
  struct Progress {
    double strain, stress, time_s, wall_s, steps_per_s;
    std::int64_t steps;
  };
  std::function<void(const Progress&)> on_progress;
  double progress_every_s = 0.5;
};

struct RunResult {
  std::string status;        // ok | max_strain | max_time | max_steps | timeout | unstable
  std::string message;
  nlohmann::json outcomes;   // scalar outcomes (strength_Pa, strain_at_peak, ...)
  nlohmann::json summary;    // the whole run record (scene, derived numerics, outcomes, provenance)
  Series series;
  std::vector<ProbeProfile> profiles;  // at output.profile_every_strain and at the peak
};

RunResult run_scene(const Scene& scene, const RunOptions& options = {});

// Provenance common to every record: code version (git describe at build), model version, host.
nlohmann::json provenance();

}  // namespace hca
