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

#include "engine/scene.hpp"

namespace hca {

class Simulation;

struct Series {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
};

// Pore pressure and mean stress along the probe line (the mid-height row) at one moment.
struct ProbeProfile {
  std::string label;  // "peak", "strain_0.001", ...
  double strain = 0, stress = 0;  // axial, in the loading sense
  std::vector<double> x, pressure, mean;  // m, Pa (absolute), Pa (tension positive)
};

struct RunOptions {
  std::filesystem::path out_dir;  // empty: write nothing
  bool print_stages = false;      // print the stage list and derived numerics to stderr
  // Called at each requested axial strain (magnitude, ascending) and once at the end.
  std::vector<double> snapshot_strains;
  std::function<void(const Simulation&, const std::string& label)> on_snapshot;
};

struct RunResult {
  std::string status;        // ok | max_strain | max_steps | timeout | unstable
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
