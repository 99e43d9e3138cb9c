#pragma once
// A calibration file (TOML, docs/calibrate.md): a base scene (or a study's base, variables and
// derived settings), the scene keys to calibrate with their bounds, a measured table (CSV) whose
// columns are the conditions of each measurement, the outcome and optionally its sigma, and the
// optimizer's settings. read_calibration() validates everything at the edge and throws
// hca::InputError naming file, line, key, value and what is allowed; it runs and writes nothing.
#include <cstdint>
#include <string>
#include <vector>

#include "engine/params.hpp"
#include "sweep/study.hpp"

namespace hca::calib {

// One calibrated scene key. The optimizer works on u in [0, 1]:
//   linear: theta = lo + u (hi - lo);   log: log10 theta = log10 lo + u (log10 hi - log10 lo).
struct CalibParam {
  std::string key, unit;
  double start = 0, lo = 0, hi = 0;
  bool log = false;
  SourceLoc where;

  double to_unit(double theta) const;  // theta -> u
  double from_unit(double u) const;    // u -> theta
};

// One measurement: the values of the condition columns, the measured outcome and its sigma
// (1 in the outcome's unit when the table has no sigma column).
struct DataRow {
  std::vector<double> conditions;
  double y = 0, sigma = 1;
  std::size_t line = 0;  // 1-based line in the CSV
};

struct Calibration {
  std::string file, text, name;
  sweep::Study study;  // base scene, variables and derived settings (no factors)
  std::vector<CalibParam> params;
  std::string data_file;
  std::vector<std::string> conditions;  // condition columns: scene keys or study variables
  std::string outcome, sigma_column;    // sigma_column "" = unweighted
  std::vector<DataRow> rows;
  std::string method = "bobyqa";        // bobyqa | surrogate
  int budget = 300;                     // engine runs at most (distinct runs, the Jacobian's included)
  int multistart = 0;                   // extra BOBYQA starts from seeded random points
  std::uint64_t seed = 1;
  double jacobian_step = 0.02;          // relative step of the finite-difference Jacobian
  double tolerance = 1e-3;              // stop when a step moves u by less than this
  double initial_step = 0.1;            // first trust radius, in u
  bool series = false;                  // store each run's time series
  bool weighted() const { return !sigma_column.empty(); }
};

Calibration read_calibration(const std::string& path);

// The outcomes that are only a result when the run ended by its stop rule (status "ok").
bool needs_ok_status(const std::string& outcome);

}  // namespace hca::calib
