// The calibration's report: calibration.json, the terminal table, eq. 13 through the calibrated
// model (when the outcome is a strength) and the figure; and the driver run_calibrate().
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <set>

#include "calib/calibrate.hpp"
#include "fit/error.hpp"
#include "fit/plot.hpp"
#include "fit/report.hpp"
#include "sweep/interrupt.hpp"
#include "sweep/mpi_farm.hpp"

namespace hca::calib {

namespace fs = std::filesystem;

namespace {

// Above this reduced chi2 a weighted fit is flagged: the model misses the data by more than their
// sigma (about 1 is a fit within the noise; 3 is well beyond the chi2 spread of a few dozen rows).
constexpr double kMaxReducedChi2 = 3;

nlohmann::json finite(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

// Quality figures with the definitions of fit/ (fit/solver.cpp): weighted R^2 about the weighted
// mean, lmfit's AIC = n ln(chi2/n) + 2k and BIC = n ln(chi2/n) + k ln n.
nlohmann::json quality(const Calibration& cal, const Evaluation& e, bool scaled) {
  const double n = double(cal.rows.size()), k = double(cal.params.size());
  double wsum = 0, wy = 0;
  for (const auto& r : cal.rows) {
    wsum += 1 / (r.sigma * r.sigma);
    wy += r.y / (r.sigma * r.sigma);
  }
  double sst = 0;
  for (const auto& r : cal.rows) sst += std::pow((r.y - wy / wsum) / r.sigma, 2);
  const double lnchi = std::log(std::max(e.chi2, std::numeric_limits<double>::min()) / n);
  double rel = 0;
  for (std::size_t i = 0; i < cal.rows.size(); ++i)
    rel += std::pow(e.residuals[i] * cal.rows[i].sigma / cal.rows[i].y, 2);
  return {{"chi2", e.chi2},
          {"reduced_chi2", finite(n > k ? e.chi2 / (n - k) : NAN)},
          {"r2", finite(sst > 0 ? 1 - e.chi2 / sst : NAN)},
          {"aic", n * lnchi + 2 * k},
          {"bic", n * lnchi + std::log(n) * k},
          {"rms_relative_residual", std::sqrt(rel / n)},
          {"n_points", cal.rows.size()},
          {"n_free", cal.params.size()},
          {"failed_rows", e.failed},
          {"weighted", cal.weighted()},
          {"covariance_scaled", scaled}};
}

// Eq. 13 fitted through the calibrated model's values against A_fluid (fit/ "logistic").
nlohmann::json logistic_through(const Calibration& cal, const Evaluation& best, std::vector<std::string>& warnings) {
  if (cal.outcome != "strength_Pa" && cal.outcome != "first_failure_stress_Pa") return nullptr;
  fit::Table t;
  t.columns = {"a_fluid_Pa", cal.outcome};
  t.source = "the calibrated model";
  std::set<double> xs;
  for (const auto& r : best.rows)
    if (r.ok && std::isfinite(r.a_fluid_Pa) && r.a_fluid_Pa > 0) {
      t.rows.push_back({r.a_fluid_Pa, r.value});
      xs.insert(r.a_fluid_Pa);
    }
  if (xs.size() < 5) {
    warnings.push_back(fmt::format("eq. 13 is not fitted through the model: {} distinct values of A_fluid at the "
                                   "data (it needs 5 for its 4 parameters)", xs.size()));
    return nullptr;
  }
  try {
    fit::FitOptions fo;
    fo.x_column = "a_fluid_Pa";
    fo.y_column = cal.outcome;
    const fit::FitResult fr = fit::fit_law("logistic", t, fo);
    nlohmann::json j = fit::to_json(fr);
    std::vector<double> cx;
    const double lo = std::log10(*xs.begin()) - 0.5, hi = std::log10(*xs.rbegin()) + 0.5;
    for (int k = 0; k <= 120; ++k) cx.push_back(std::pow(10.0, lo + (hi - lo) * k / 120.0));
    j["curve"] = {{"x", cx}, {"y", fit::evaluate(fr, cx)}};
    return j;
  } catch (const fit::FitError& e) {
    warnings.push_back(std::string("eq. 13 could not be fitted through the model: ") + e.what());
    return nullptr;
  }
}

}  // namespace

nlohmann::json report_json(const Calibration& cal, const std::string& method, const OptimizerResult& opt,
                           const Uncertainty& unc, const RunCounts& counts, std::size_t budget_optimizer,
                           const std::string& db) {
  const Evaluation& b = opt.best;
  std::vector<std::string> warnings = unc.warnings;
  nlohmann::json params = nlohmann::json::array();
  std::vector<std::string> at_bounds;
  for (std::size_t j = 0; j < cal.params.size(); ++j) {
    const auto& p = cal.params[j];
    const double span = p.hi - p.lo;
    const bool at_bound = std::abs(b.theta[j] - p.lo) < 1e-6 * span || std::abs(p.hi - b.theta[j]) < 1e-6 * span;
    if (at_bound) {
      warnings.push_back(p.key + " ended at a bound: not identified (no standard error); widen its bounds, or the "
                                 "data push it there");
      at_bounds.push_back(p.key);
    }
    // a value at a bound is the bound, not an estimate: it has no standard error
    const double se = at_bound ? NAN : unc.stderr_[j];
    params.push_back({{"key", p.key},
                      {"unit", p.unit},
                      {"value", b.theta[j]},
                      {"stderr", finite(se)},
                      {"relative_stderr", finite(se / std::abs(b.theta[j]))},
                      {"identified", !at_bound},
                      {"start", p.start},
                      {"bounds", {p.lo, p.hi}},
                      {"scale", p.log ? "log" : "linear"},
                      {"at_bound", at_bound},
                      {"jacobian_step", unc.steps[j]}});
  }
  nlohmann::json corr = nlohmann::json::object();
  for (std::size_t j = 0; j < cal.params.size(); ++j)
    for (std::size_t k = 0; k < cal.params.size(); ++k) corr[cal.params[j].key][cal.params[k].key] = finite(unc.correlation[j][k]);
  nlohmann::json rows = nlohmann::json::array();
  for (std::size_t i = 0; i < cal.rows.size(); ++i) {
    nlohmann::json c = nlohmann::json::object();
    for (std::size_t k = 0; k < cal.conditions.size(); ++k) c[cal.conditions[k]] = cal.rows[i].conditions[k];
    const auto& r = b.rows[i];
    const auto& s = opt.start.rows[i];
    rows.push_back({{"line", cal.rows[i].line},
                    {"conditions", c},
                    {"measured", cal.rows[i].y},
                    {"sigma", cal.weighted() ? finite(cal.rows[i].sigma) : nlohmann::json(nullptr)},
                    {"model", r.ok ? finite(r.value) : nlohmann::json(nullptr)},
                    {"model_at_start", s.ok ? finite(s.value) : nlohmann::json(nullptr)},
                    {"residual", b.residuals[i]},
                    {"status", r.status},
                    {"run_id", r.run_id},
                    {"a_fluid_Pa", finite(r.a_fluid_Pa)}});
  }
  nlohmann::json jac = nlohmann::json::array();
  for (const auto& row : unc.jacobian) {
    nlohmann::json a = nlohmann::json::array();
    for (double x : row) a.push_back(finite(x));
    jac.push_back(a);
  }
  const nlohmann::json logistic = logistic_through(cal, b, warnings);
  if (b.failed) warnings.push_back(fmt::format("{} data rows have no outcome at the optimum (failed runs)", b.failed));
  const nlohmann::json q = quality(cal, b, unc.scaled);
  if (cal.weighted() && q["reduced_chi2"].is_number() && q["reduced_chi2"].get<double>() > kMaxReducedChi2)
    warnings.push_back(fmt::format("the model does not fit the data within its sigma (reduced chi2 {:.3g} > {:g})",
                                   q["reduced_chi2"].get<double>(), kMaxReducedChi2));
  // The verdict: an answer only when the optimizer converged and no parameter sits at a bound.
  std::string reason;
  if (!opt.converged) {
    reason = fmt::format("not converged: {} before the tolerance was met", opt.stop_reason);
  } else if (!at_bounds.empty()) {
    std::string keys;
    for (const auto& k : at_bounds) keys += (keys.empty() ? "" : ", ") + k;
    reason = fmt::format("the optimizer stopped on its tolerance ({}), but {} ended at a bound: not identified",
                         opt.stop_reason, keys);
  } else {
    reason = opt.stop_reason;
  }
  return {{"calibration", cal.file},
          {"converged", opt.converged && at_bounds.empty()},
          {"reason", reason},
          {"name", cal.name},
          {"base", cal.study.base_file},
          {"data", cal.data_file},
          {"outcome", cal.outcome},
          {"sigma_column", cal.sigma_column},
          {"conditions", cal.conditions},
          {"method", method},
          {"objective", "chi2 = sum ((measured - model) / sigma)^2; a failed run counts as model = 0"},
          {"parameters", params},
          {"correlation", corr},
          {"jacobian",
           {{"kind", "central differences at the optimum (one-sided steps are clipped to the bounds)"},
            {"relative_step", cal.jacobian_step},
            {"d_model_d_theta", jac}}},
          {"quality", q},
          {"quality_at_start", quality(cal, opt.start, unc.scaled)},
          {"optimizer",
           {{"method", method},
            {"evaluations", opt.evaluations},
            {"stop", opt.stop_reason},
            {"tolerance_u", cal.tolerance},
            {"initial_step_u", cal.initial_step},
            {"multistart", cal.multistart},
            {"seed", cal.seed},
            {"starts", opt.starts}}},
          {"runs",
           {{"distinct", counts.distinct},
            {"executed_now", counts.executed},
            {"from_store", counts.from_store},
            {"asked", counts.asked},
            {"failed", counts.failed},
            {"budget", cal.budget},
            {"budget_optimizer", budget_optimizer},
            {"jacobian", 2 * cal.params.size() * cal.rows.size()}}},
          {"rows", rows},
          {"logistic", logistic},
          {"store", db},
          {"model_version", kModelVersion},
          {"warnings", warnings}};
}

std::string report_table(const nlohmann::json& r) {
  std::string s = fmt::format("calibration {} ({}): {} rows of {}, method {}\n", r["name"].get<std::string>(),
                              r["calibration"].get<std::string>(), r["quality"]["n_points"].get<std::size_t>(),
                              r["outcome"].get<std::string>(), r["method"].get<std::string>());
  s += fmt::format("  verdict: {} ({})\n", r["converged"].get<bool>() ? "converged" : "NOT converged",
                   r["reason"].get<std::string>());
  s += fmt::format("  {:<32} {:>14} {:>12} {:>9} {:>14}\n", "parameter", "value", "stderr", "rel", "start");
  for (const auto& p : r["parameters"]) {
    const std::string se = !p["identified"].get<bool>()
                               ? fmt::format("{:>22}", "at bound, not identified")
                               : fmt::format("{:>12.4g} {:>8.3f}%", p["stderr"].is_null() ? NAN : p["stderr"].get<double>(),
                                             p["relative_stderr"].is_null() ? NAN : 100 * p["relative_stderr"].get<double>());
    s += fmt::format("  {:<32} {:>14.6g} {} {:>14.6g}  {}\n", p["key"].get<std::string>(), p["value"].get<double>(), se,
                     p["start"].get<double>(), p["unit"].get<std::string>());
  }
  if (r["parameters"].size() > 1) {
    s += "  correlation:";
    const auto& ps = r["parameters"];
    for (std::size_t j = 0; j < ps.size(); ++j)
      for (std::size_t k = j + 1; k < ps.size(); ++k) {
        const auto& c = r["correlation"][ps[j]["key"].get<std::string>()][ps[k]["key"].get<std::string>()];
        s += fmt::format(" {} ~ {}: {:.3f};", ps[j]["key"].get<std::string>(), ps[k]["key"].get<std::string>(),
                         c.is_null() ? NAN : c.get<double>());
      }
    s += "\n";
  }
  const auto& q = r["quality"];
  s += fmt::format("  chi2 {:.4g}, reduced {:.4g}, R^2 {:.6f}, rms relative residual {:.3g}%, AIC {:.4g}, BIC {:.4g}{}\n",
                   q["chi2"].get<double>(), q["reduced_chi2"].is_null() ? NAN : q["reduced_chi2"].get<double>(),
                   q["r2"].is_null() ? NAN : q["r2"].get<double>(), 100 * q["rms_relative_residual"].get<double>(),
                   q["aic"].get<double>(), q["bic"].get<double>(),
                   q["covariance_scaled"].get<bool>() ? " (no sigma: covariance scaled by reduced chi2)" : "");
  const auto& n = r["runs"];
  s += fmt::format("  engine runs: {} distinct ({} run now, {} from the store; {} for the Jacobian, relative step {}); "
                   "{} evaluations; stop: {}\n",
                   n["distinct"].get<std::size_t>(), n["executed_now"].get<std::size_t>(),
                   n["from_store"].get<std::size_t>(), n["jacobian"].get<std::size_t>(),
                   r["jacobian"]["relative_step"].get<double>(), r["optimizer"]["evaluations"].get<std::size_t>(),
                   r["optimizer"]["stop"].get<std::string>());
  for (const auto& w : r["warnings"]) s += "  warning: " + w.get<std::string>() + "\n";
  return s;
}

int run_calibrate(const CalibrateOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  // Under mpirun, rank 0 calibrates (the only writer) and farms each batch's runs over ranks
  // 1..N-1, which make each task's point from the values it carries (the design grows as the
  // optimizer asks).
  sweep::MpiSession mpi_session;
  const sweep::MpiContext& mpi = mpi_session.context();
  std::unique_ptr<sweep::Executor> farm;
  if (mpi.active && mpi.rank == 0) farm = sweep::make_mpi_farm(mpi);  // stops the workers on any exit
  const Calibration cal = read_calibration(o.file);
  const std::string method = o.method.empty() ? cal.method : o.method;
  const std::string db = o.db.empty() ? fmt::format("results/{}/study.sqlite", cal.name) : o.db;
  const fs::path store_dir = fs::path(db).parent_path().empty() ? fs::path(".") : fs::path(db).parent_path();
  if (mpi.active && mpi.rank > 0) {
    const sweep::Study st = calibration_study(cal);
    // a task whose values make no point is answered with an error run (the worker stays up)
    sweep::mpi_worker(mpi, st, [&st](const sweep::Task& t) -> std::optional<sweep::Point> {
      try {
        return point_of_values(st, t.point, t.values);
      } catch (const std::exception&) {
        return std::nullopt;
      }
    }, store_dir);
    return 0;
  }
  const fs::path out = o.out_dir.empty() ? store_dir : fs::path(o.out_dir);
  const std::size_t jac = 2 * cal.params.size() * cal.rows.size();
  if (std::size_t(cal.budget) < jac + cal.rows.size())
    throw InputError(SourceLoc{cal.file, 0, 0}, "calibrate.budget", std::to_string(cal.budget),
                     fmt::format("the budget does not cover one evaluation ({} runs) and the Jacobian ({} runs)",
                                 cal.rows.size(), jac),
                     fmt::format("budget >= {} (several times that for the optimizer)", jac + cal.rows.size()));
  std::string resume = "hca calibrate " + sweep::shell_word(o.file) + " --db " + sweep::shell_word(db);
  if (!o.method.empty()) resume += " --method " + sweep::shell_word(o.method);
  if (!o.out_dir.empty()) resume += " --out " + sweep::shell_word(o.out_dir);
  if (o.jobs > 1) resume += " --jobs " + std::to_string(o.jobs);
  std::optional<sweep::InterruptMessage> interrupt;
  if (!mpi.active) interrupt.emplace("hca calibrate", db, resume);
  EngineRuns runs(cal, db, o.jobs, o.quiet, farm.get());
  if (!o.quiet)
    std::cerr << fmt::format("hca calibrate: {}: {} parameters, {} data rows, method {}, budget {} runs ({} kept for "
                             "the Jacobian); store {}\n",
                             cal.name, cal.params.size(), cal.rows.size(), method, cal.budget, jac, db);
  const std::size_t budget_opt = std::size_t(cal.budget) - jac;
  const OptimizerResult opt = optimize(cal, method, runs, budget_opt, o.quiet);
  const Uncertainty unc = uncertainty(cal, runs, opt.best);
  nlohmann::json rep = report_json(cal, method, opt, unc, runs.counts(), budget_opt, db);
  rep["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  fs::create_directories(out);
  const fs::path json = out / "calibration.json";
  {
    std::ofstream f(json);
    if (!f) throw std::runtime_error("cannot write " + json.string());
    f << rep.dump(1) << "\n";
  }
  std::cout << report_table(rep);
  std::cout << "  report: " << json.string() << "\n";
  if (o.plot) {
    const std::string script = fit::script_path("plot_calibration.py");
    if (!fs::exists(script)) throw std::runtime_error("the figure script was not found: " + script);
    const fs::path png = out / "calibration.png";
    std::string python;
    try {
      python = fit::python_with_matplotlib();
    } catch (const fit::FitError& e) {
      std::cerr << "hca calibrate: no figure: " << e.what() << "\n";
    }
    if (!python.empty()) {
      const std::string cmd =
          fmt::format("{} {} {} {}", python, sweep::shell_word(script), sweep::shell_word(json.string()), sweep::shell_word(png.string()));
      if (std::system(cmd.c_str()) != 0) throw std::runtime_error("the figure script failed: " + cmd);
      std::cout << "  figure: " << png.string() << "\n";
    }
  }
  return 0;
}

}  // namespace hca::calib
