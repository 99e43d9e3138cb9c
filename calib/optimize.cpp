// The optimizer stage of a calibration (NLopt BOBYQA with multistart, or the surrogate) and the
// finite-difference Jacobian at the optimum (calibrate.hpp gives the method).
#include <fmt/format.h>
#include <nlopt.hpp>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <optional>
#include <random>

#include "calib/calibrate.hpp"

namespace hca::calib {

namespace {

std::vector<double> theta_of(const Calibration& cal, const std::vector<double>& u) {
  std::vector<double> th(u.size());
  for (std::size_t j = 0; j < u.size(); ++j) th[j] = cal.params[j].from_unit(std::clamp(u[j], 0.0, 1.0));
  return th;
}

std::string theta_text(const Calibration& cal, const std::vector<double>& th) {
  std::string s;
  for (std::size_t j = 0; j < th.size(); ++j) s += fmt::format("{}{} = {:.6g}", j ? ", " : "", cal.params[j].key, th[j]);
  return s;
}

struct BudgetReached {};

// Evaluates parameter vectors (unit coordinates) in one batch, within the run budget.
class Evaluator {
 public:
  Evaluator(const Calibration& cal, EngineRuns& runs, std::size_t budget, bool quiet)
      : cal_(cal), runs_(runs), budget_(budget), quiet_(quiet) {}
  std::vector<Evaluation> operator()(const std::vector<std::vector<double>>& us) {
    std::vector<std::vector<double>> th;
    for (const auto& u : us) th.push_back(theta_of(cal_, u));
    if (runs_.counts().distinct + runs_.new_runs(th) > budget_) throw BudgetReached{};
    const auto out = runs_.evaluate(th);
    std::vector<Evaluation> ev;
    for (std::size_t k = 0; k < us.size(); ++k) {
      std::vector<double> u = us[k];
      for (auto& x : u) x = std::clamp(x, 0.0, 1.0);
      ev.push_back(score(cal_, u, out[k]));
      ++evaluations;
      if (!best || ev.back().chi2 < best->chi2) best = ev.back();
      if (!quiet_)
        std::cerr << fmt::format("hca calibrate: {:4d}  chi2 = {:<12.6g} {}{}\n", evaluations, ev.back().chi2,
                                 theta_text(cal_, ev.back().theta),
                                 ev.back().failed ? fmt::format(" ({} runs failed)", ev.back().failed) : "");
    }
    if (!ev.empty()) runs_.record_progress(evaluations, ev.back().chi2, best->chi2);
    return ev;
  }
  Evaluation one(const std::vector<double>& u) { return (*this)({u}).front(); }
  std::size_t evaluations = 0;
  std::optional<Evaluation> best;

 private:
  const Calibration& cal_;
  EngineRuns& runs_;
  std::size_t budget_;
  bool quiet_;
};

struct BobyqaData {
  Evaluator* ev;
  Evaluation* local_best;
};

double bobyqa_objective(unsigned n, const double* u, double*, void* data) {
  auto* d = static_cast<BobyqaData*>(data);
  try {
    Evaluation e = d->ev->one(std::vector<double>(u, u + n));
    if (d->local_best->u.empty() || e.chi2 < d->local_best->chi2) *d->local_best = e;
    return e.chi2;
  } catch (const BudgetReached&) {
    throw nlopt::forced_stop();
  }
}

std::string nlopt_reason(nlopt::result r) {
  switch (r) {
    case nlopt::XTOL_REACHED: return "tolerance reached (a step moved u by less than the tolerance)";
    case nlopt::FTOL_REACHED: return "chi2 changed by less than its tolerance";
    case nlopt::MAXEVAL_REACHED: return "evaluation limit";
    case nlopt::SUCCESS: return "success";
    case nlopt::STOPVAL_REACHED: return "chi2 reached its stop value";
    default: return fmt::format("NLopt status {}", int(r));
  }
}

void bobyqa(const Calibration& cal, Evaluator& ev, OptimizerResult& res, std::string& stop) {
  const unsigned n = unsigned(cal.params.size());
  std::vector<std::vector<double>> starts;
  std::vector<double> u0;
  for (const auto& p : cal.params) u0.push_back(p.to_unit(p.start));
  starts.push_back(u0);
  std::mt19937_64 rng(cal.seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  for (int s = 0; s < cal.multistart; ++s) {
    std::vector<double> u(n);
    for (auto& x : u) x = uni(rng);
    starts.push_back(u);
  }
  for (std::size_t s = 0; s < starts.size(); ++s) {
    Evaluation local;
    BobyqaData data{&ev, &local};
    nlopt::opt o(nlopt::LN_BOBYQA, n);
    o.set_lower_bounds(std::vector<double>(n, 0.0));
    o.set_upper_bounds(std::vector<double>(n, 1.0));
    o.set_min_objective(bobyqa_objective, &data);
    o.set_xtol_abs(cal.tolerance);
    o.set_initial_step(cal.initial_step);
    std::vector<double> u = starts[s];
    double f = 0;
    std::string why;
    bool budget = false;
    try {
      const nlopt::result r = o.optimize(u, f);
      why = nlopt_reason(r);
      // a tolerance or a stop value ends a start as converged; an evaluation limit does not
      const bool tol = r == nlopt::XTOL_REACHED || r == nlopt::FTOL_REACHED || r == nlopt::SUCCESS ||
                       r == nlopt::STOPVAL_REACHED;
      res.converged = (s == 0 || res.converged) && tol;
    } catch (const nlopt::forced_stop&) {
      why = "run budget reached";
      budget = true;
    } catch (const std::exception& e) {
      why = std::string("NLopt stopped: ") + e.what();
      res.converged = false;
    }
    nlohmann::json js = {{"origin", s == 0 ? "start" : "random"},
                         {"start", theta_of(cal, starts[s])},
                         {"stop", why}};
    if (!local.u.empty()) js.update({{"best", local.theta}, {"chi2", local.chi2}});
    res.starts.push_back(js);
    stop = why;
    if (budget) {  // the remaining starts never ran
      res.converged = false;
      break;
    }
  }
}

// min ||r + J d||^2 over the box lo <= d <= hi (a small convex QP; NLopt L-BFGS with bounds).
struct GaussNewtonData {
  const Eigen::MatrixXd* J;
  const Eigen::VectorXd* r;
};
double gn_objective(unsigned n, const double* d, double* grad, void* data) {
  auto* g = static_cast<GaussNewtonData*>(data);
  const Eigen::VectorXd e = *g->r + *g->J * Eigen::Map<const Eigen::VectorXd>(d, n);
  if (grad) Eigen::Map<Eigen::VectorXd>(grad, n) = 2.0 * g->J->transpose() * e;
  return e.squaredNorm();
}

void surrogate(const Calibration& cal, Evaluator& ev, OptimizerResult& res, std::string& stop) {
  const std::size_t n = cal.params.size(), m = cal.rows.size();
  std::vector<double> u0;
  for (const auto& p : cal.params) u0.push_back(p.to_unit(p.start));
  std::vector<Evaluation> S;  // every evaluated vector
  double delta = cal.initial_step;
  auto batch = [&](const std::vector<std::vector<double>>& us) {
    for (auto& e : ev(us)) S.push_back(std::move(e));
  };
  Evaluation b;
  try {
    // The start and one step along each axis (inwards at a bound): the first linear models.
    std::vector<std::vector<double>> first{u0};
    for (std::size_t j = 0; j < n; ++j) {
      auto u = u0;
      u[j] += u0[j] + delta / 2 <= 1.0 ? delta / 2 : -delta / 2;
      first.push_back(u);
    }
    batch(first);
    b = S.front();
    for (int it = 0; it < 1000; ++it) {
      // Linear model r(u) ~ r_b + J (u - u_b), fitted to the 2n stored vectors nearest u_b.
      std::vector<std::pair<double, std::size_t>> near;
      for (std::size_t k = 0; k < S.size(); ++k) {
        double dist = 0;
        for (std::size_t j = 0; j < n; ++j) dist = std::max(dist, std::abs(S[k].u[j] - b.u[j]));
        if (dist > 1e-12) near.emplace_back(dist, k);
      }
      std::sort(near.begin(), near.end());
      const std::size_t use = std::min(near.size(), 2 * n);
      Eigen::MatrixXd D(use, n), R(use, m);
      for (std::size_t q = 0; q < use; ++q) {
        const auto& e = S[near[q].second];
        for (std::size_t j = 0; j < n; ++j) D(q, j) = e.u[j] - b.u[j];
        for (std::size_t i = 0; i < m; ++i) R(q, i) = e.residuals[i] - b.residuals[i];
      }
      Eigen::JacobiSVD<Eigen::MatrixXd> svd(D, Eigen::ComputeThinU | Eigen::ComputeThinV);
      const auto sv = svd.singularValues();
      if (use < n || sv(n - 1) < 1e-3 * std::max(delta, cal.tolerance)) {
        // Poorly spread points: a geometry step along each axis at the current radius.
        std::vector<std::vector<double>> geo;
        for (std::size_t j = 0; j < n; ++j) {
          auto u = b.u;
          u[j] += u[j] + delta <= 1.0 ? delta : -delta;
          geo.push_back(u);
        }
        batch(geo);
        continue;
      }
      const Eigen::MatrixXd J = svd.solve(R).transpose();  // m x n
      const Eigen::VectorXd r = Eigen::Map<const Eigen::VectorXd>(b.residuals.data(), Eigen::Index(m));
      std::vector<double> lo(n), hi(n), d(n, 0.0);
      for (std::size_t j = 0; j < n; ++j) {
        lo[j] = std::max(-delta, -b.u[j]);
        hi[j] = std::min(delta, 1.0 - b.u[j]);
      }
      GaussNewtonData gd{&J, &r};
      nlopt::opt o(nlopt::LD_LBFGS, unsigned(n));
      o.set_lower_bounds(lo);
      o.set_upper_bounds(hi);
      o.set_min_objective(gn_objective, &gd);
      o.set_xtol_abs(1e-3 * cal.tolerance);
      o.set_maxeval(500);
      double pred_chi2 = 0;
      try {
        o.optimize(d, pred_chi2);
      } catch (const std::exception&) {
        pred_chi2 = gn_objective(unsigned(n), d.data(), nullptr, &gd);
      }
      double step = 0;
      for (double x : d) step = std::max(step, std::abs(x));
      if (step < cal.tolerance) {
        stop = "converged: the model's step is below the tolerance";
        break;
      }
      std::vector<double> u = b.u;
      for (std::size_t j = 0; j < n; ++j) u[j] += d[j];
      batch({u});
      const Evaluation& e = S.back();
      const double pred = b.chi2 - pred_chi2, actual = b.chi2 - e.chi2;
      const double rho = pred > 0 ? actual / pred : -1;
      if (e.chi2 < b.chi2) {
        b = e;
        if (rho > 0.75 && step > 0.99 * delta) delta = std::min(2 * delta, 0.5);
        else if (rho < 0.25) delta = std::max(step / 2, 0.0);
      } else {
        delta = step / 2;
      }
      if (delta < cal.tolerance) {
        stop = "converged: the trust region is below the tolerance";
        break;
      }
    }
  } catch (const BudgetReached&) {
    stop = "run budget reached";
  }
  res.converged = stop.rfind("converged", 0) == 0;
  if (stop.empty()) stop = "the iteration limit (1000 trust-region steps)";
  res.starts.push_back({{"origin", "start"}, {"start", theta_of(cal, u0)}, {"stop", stop}});
  if (!S.empty()) res.starts.back().update({{"best", ev.best->theta}, {"chi2", ev.best->chi2}});
}

}  // namespace

Evaluation score(const Calibration& cal, const std::vector<double>& u, const std::vector<RowOutcome>& rows) {
  Evaluation e;
  e.u = u;
  e.theta = theta_of(cal, u);
  e.rows = rows;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const double m = rows[i].ok ? rows[i].value : 0.0;  // a failed run: no outcome, the whole value is missed
    e.failed += rows[i].ok ? 0 : 1;
    const double r = (cal.rows[i].y - m) / cal.rows[i].sigma;
    e.residuals.push_back(r);
    e.chi2 += r * r;
  }
  return e;
}

OptimizerResult optimize(const Calibration& cal, const std::string& method, EngineRuns& runs,
                         std::size_t run_budget, bool quiet) {
  OptimizerResult res;
  Evaluator ev(cal, runs, run_budget, quiet);
  std::vector<double> u0;
  for (const auto& p : cal.params) u0.push_back(p.to_unit(p.start));
  std::string stop;
  if (method == "surrogate") surrogate(cal, ev, res, stop);
  else bobyqa(cal, ev, res, stop);
  if (!ev.best) throw std::runtime_error(fmt::format("the run budget ({} runs) does not allow one evaluation of the "
                                                     "{} data rows", run_budget, cal.rows.size()));
  res.best = *ev.best;
  res.evaluations = ev.evaluations;
  res.stop_reason = stop;
  res.start = score(cal, u0, runs.evaluate({theta_of(cal, u0)}).front());  // stored: no new run
  return res;
}

Uncertainty uncertainty(const Calibration& cal, EngineRuns& runs, const Evaluation& best) {
  const std::size_t n = cal.params.size(), m = cal.rows.size();
  Uncertainty u;
  std::vector<std::vector<double>> th;
  std::vector<double> step(n);
  for (std::size_t j = 0; j < n; ++j) {
    const auto& p = cal.params[j];
    const double t = best.theta[j];
    const double h = cal.jacobian_step * (t != 0 ? std::abs(t) : p.hi - p.lo);
    auto plus = best.theta, minus = best.theta;
    plus[j] = std::min(t + h, p.hi);
    minus[j] = std::max(t - h, p.lo);
    th.push_back(plus);
    th.push_back(minus);
    step[j] = plus[j] - minus[j];
  }
  const auto out = runs.evaluate(th);
  u.steps = step;
  u.jacobian.assign(m, std::vector<double>(n, NAN));
  Eigen::MatrixXd J(m, n);
  std::size_t bad_rows = 0;
  std::vector<bool> row_ok(m, true);
  for (std::size_t i = 0; i < m; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      const auto& a = out[2 * j][i];
      const auto& b = out[2 * j + 1][i];
      if (a.ok && b.ok && step[j] > 0) u.jacobian[i][j] = (a.value - b.value) / step[j];
      else row_ok[i] = false;
      J(Eigen::Index(i), Eigen::Index(j)) = u.jacobian[i][j] / cal.rows[i].sigma;  // weighted
    }
  for (std::size_t i = 0; i < m; ++i)
    if (!row_ok[i]) {
      ++bad_rows;
      J.row(Eigen::Index(i)).setZero();
    }
  if (bad_rows)
    u.warnings.push_back(fmt::format("{} data rows left out of the covariance: a run of the Jacobian failed", bad_rows));
  // In relative units (columns times |theta_j|) the normal matrix is well scaled whatever the
  // parameters' units (Pa next to a dimensionless factor); C is scaled back below.
  Eigen::VectorXd scale(n);
  for (std::size_t j = 0; j < n; ++j)
    scale(Eigen::Index(j)) = best.theta[j] != 0 ? std::abs(best.theta[j]) : cal.params[j].hi - cal.params[j].lo;
  const Eigen::MatrixXd Js = J * scale.asDiagonal();
  const Eigen::MatrixXd A = Js.transpose() * Js;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(A);
  u.stderr_.assign(n, std::numeric_limits<double>::infinity());
  u.correlation.assign(n, std::vector<double>(n, NAN));
  if (!lu.isInvertible()) {
    u.warnings.push_back("the Jacobian is singular: the data do not determine every parameter (standard errors are "
                         "infinite)");
    return u;
  }
  Eigen::MatrixXd C = scale.asDiagonal() * lu.inverse() * scale.asDiagonal();
  const std::size_t used = m - bad_rows;
  if (!cal.weighted()) {
    u.scaled = true;
    C *= used > n ? best.chi2 / double(used - n) : NAN;
  }
  for (std::size_t j = 0; j < n; ++j) u.stderr_[j] = std::sqrt(C(Eigen::Index(j), Eigen::Index(j)));
  for (std::size_t j = 0; j < n; ++j)
    for (std::size_t k = 0; k < n; ++k)
      u.correlation[j][k] = C(Eigen::Index(j), Eigen::Index(k)) / (u.stderr_[j] * u.stderr_[k]);
  return u;
}

}  // namespace hca::calib
