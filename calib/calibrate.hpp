#pragma once
// `hca calibrate CALIB.toml`: fit scene keys of the engine to a measured table by weighted least
// squares, every engine run through a study store (engine_runs.hpp). Method (docs/calibrate.md):
//   chi2(theta) = sum_i ((y_i - m_i(theta)) / sigma_i)^2,  a failed run counting as m_i = 0;
//   minimised over the bounds by NLopt BOBYQA (optional multistart) or by the surrogate (linear
//   models of the residuals fitted to the stored runs, Gauss-Newton steps in a trust region);
//   standard errors from a central finite-difference Jacobian at the optimum:
//   C = (J^T W J)^-1 (times chi2 / (n - p) when the data have no sigma).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "calib/calibration.hpp"
#include "calib/engine_runs.hpp"

namespace hca::calib {

struct CalibrateOptions {
  std::string file;
  std::string db;       // "" = results/<name>/study.sqlite
  std::string out_dir;  // "" = the store's folder
  std::string method;   // "" = the file's
  int jobs = 1;
  bool quiet = false, plot = true;
};

// One evaluated parameter vector.
struct Evaluation {
  std::vector<double> u, theta;   // unit and natural coordinates
  std::vector<RowOutcome> rows;
  std::vector<double> residuals;  // (y - m) / sigma, m = 0 for a failed run
  double chi2 = 0;
  std::size_t failed = 0;
};

// The optimizer's record.
struct OptimizerResult {
  Evaluation best, start;
  std::size_t evaluations = 0;        // parameter vectors evaluated
  std::string stop_reason;
  // Every planned start ended on a tolerance (not on the run budget or NLopt's evaluation limit).
  bool converged = false;
  std::vector<nlohmann::json> starts;  // per start: origin, start theta, best theta, chi2
};

// chi2 and residuals of the data at the outcomes `rows`.
Evaluation score(const Calibration& cal, const std::vector<double>& u, const std::vector<RowOutcome>& rows);

// The optimizer stage (bobyqa or surrogate), within `run_budget` distinct engine runs.
OptimizerResult optimize(const Calibration& cal, const std::string& method, EngineRuns& runs,
                         std::size_t run_budget, bool quiet);

int run_calibrate(const CalibrateOptions& o);

// The report: calibration.json (written) and the terminal table (returned).
struct Uncertainty {
  std::vector<double> stderr_, steps;              // natural units; steps of the Jacobian
  std::vector<std::vector<double>> jacobian;       // d m_i / d theta_j (natural), rows x params
  std::vector<std::vector<double>> correlation;
  bool scaled = false;
  std::vector<std::string> warnings;
};
Uncertainty uncertainty(const Calibration& cal, EngineRuns& runs, const Evaluation& best);
nlohmann::json report_json(const Calibration& cal, const std::string& method, const OptimizerResult& opt,
                           const Uncertainty& unc, const RunCounts& counts, std::size_t budget_optimizer,
                           const std::string& db);
std::string report_table(const nlohmann::json& report);

}  // namespace hca::calib
