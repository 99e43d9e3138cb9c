// Eq. 15 on one curve with its derived quantities and the identifiability rule (fit/eq15.hpp).
#include "fit/eq15.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

#include "fit/error.hpp"
#include "fit/laws.hpp"

namespace hca::fit {

std::vector<double> log_grid(double lo, double hi, int n) {
  std::vector<double> g(n);
  for (int i = 0; i < n; ++i) g[i] = lo * std::pow(hi / lo, double(i) / double(n - 1));
  return g;
}

namespace {

constexpr std::size_t kTau0 = 0, kTau1 = 1, kTau2 = 2, kC1 = 3, kC2 = 4, kP = 5;  // parameter order (Shear, fit/laws.hpp)
// The identifiability rule (eq15_identifiability_rule() says it in words): the 95 % bootstrap interval
// of a level narrower than kLevelWidth of the data's range, of c1, c2 and A'_crit narrower than a
// factor kLogWidth, of p narrower than kExponentWidth of p.
constexpr double kLevelWidth = 0.2, kLogWidth = 10, kExponentWidth = 0.5;

}  // namespace

double eq15_interior_minimum(const std::vector<double>& th, double lo, double hi) {
  const auto g = log_grid(lo, hi, 801);
  std::size_t best = 0;
  std::vector<double> v(g.size());
  for (std::size_t i = 0; i < g.size(); ++i) {
    v[i] = Shear::eval(g[i], th.data());  // eq. 15, the fit's own definition (fit/laws.cpp)
    if (v[i] < v[best]) best = i;
  }
  if (best == 0 || best + 1 == g.size()) return NAN;
  const double left = *std::max_element(v.begin(), v.begin() + best), right = *std::max_element(v.begin() + best, v.end());
  const double rise = std::min(left, right) - v[best];
  return rise > 1e-6 * std::abs(v[best]) ? g[best] : NAN;
}

namespace {

Derived derive(const FitResult& r, const std::function<double(const std::vector<double>&)>& g, double width_ok,
               bool log_width) {
  Derived d;
  std::vector<double> th;
  for (const auto& p : r.params) th.push_back(p.value);
  d.value = g(th);
  std::vector<double> v;
  for (const auto& b : r.bootstrap_theta)
    if (const double x = g(b); std::isfinite(x)) v.push_back(x);
  if (v.size() >= 10 && std::isfinite(d.value)) {
    std::sort(v.begin(), v.end());
    auto pct = [&](double q) { return v[std::min(v.size() - 1, static_cast<std::size_t>(q * double(v.size() - 1) + 0.5))]; };
    d.lo95 = pct(0.025);
    d.hi95 = pct(0.975);
    double m = 0, m2 = 0;
    for (double x : v) m += x;
    m /= double(v.size());
    for (double x : v) m2 += (x - m) * (x - m);
    d.error = std::sqrt(m2 / double(v.size() - 1));
    // a replicate without the quantity (no interior minimum) counts against it
    const bool most = double(v.size()) >= 0.95 * double(r.bootstrap_theta.size());
    d.identified = most && (log_width ? d.hi95 / d.lo95 < width_ok : d.hi95 - d.lo95 < width_ok);
  } else {
    d.lo95 = d.hi95 = d.error = NAN;
  }
  return d;
}

}  // namespace

std::string eq15_identifiability_rule() {
  return "A parameter counts as identified when its standard error is finite, it is not at a bound, and its 95 % "
         "bootstrap interval (case resampling, 200 replicates, one polish each from the best fit) is narrower than "
         "a fifth of the data's range R for the levels τ0, τ1, τ2 (and the limits τ0 + τ1, τ0 + τ2), than a factor "
         "10 for c1, c2 and A'_crit, and than half of p for p; A'_crit also needs an interior minimum in at least "
         "95 % of the replicates.";
}

Eq15Fit fit_eq15(const Table& t, int bootstrap, double anchor_high_Pa, std::uint64_t seed) {
  Eq15Fit f;
  double ymin = INFINITY, ymax = -INFINITY, xmin = INFINITY, xmax = 0;
  for (const auto& r : t.rows) {
    ymin = std::min(ymin, r[1]);
    ymax = std::max(ymax, r[1]);
    xmin = std::min(xmin, r[0]);
    xmax = std::max(xmax, r[0]);
  }
  const double R = std::max(ymax - ymin, 1e-9 * std::abs(ymax));
  FitOptions o;
  o.bootstrap = bootstrap;
  o.seed = o.bootstrap_seed = seed;
  f.full = fit_law("shear", t, o);
  for (const auto& p : f.full.params) {
    bool ok = std::isfinite(p.std_error) && !p.at_bound && p.bootstrap && std::isfinite(p.bootstrap->lo);
    if (ok) {
      const double w = p.bootstrap->hi - p.bootstrap->lo;
      if (p.name == "c1" || p.name == "c2") ok = p.bootstrap->hi / p.bootstrap->lo < kLogWidth;
      else if (p.name == "p") ok = w < kExponentWidth * std::abs(p.value);
      else ok = w < kLevelWidth * R;
    }
    (ok ? f.identified : f.unidentified).push_back(p.name);
  }
  auto high = [](const std::vector<double>& th) { return th[kTau0] + th[kTau1]; };
  auto low = [](const std::vector<double>& th) { return th[kTau0] + th[kTau2]; };
  auto crit = [=](const std::vector<double>& th) { return eq15_interior_minimum(th, xmin, xmax); };
  f.high = derive(f.full, high, kLevelWidth * R, false);
  f.low = derive(f.full, low, kLevelWidth * R, false);
  f.crit = derive(f.full, crit, kLogWidth, true);
  f.high_full = f.high;
  f.low_full = f.low;
  auto has = [&](const char* n) { return std::find(f.identified.begin(), f.identified.end(), n) != f.identified.end(); };
  const bool exp_term = has("tau2") && has("c2");
  auto param = [](std::size_t k) { return [k](const std::vector<double>& th) { return th[k]; }; };
  f.used = "eq. 15";
  const FitResult* src = &f.full;
  if (!exp_term && std::isfinite(anchor_high_Pa)) {
    // eq. 15 with tau2 = 0 and its A' -> infinity limit tau0 + tau1 held at the measured k = 0 value:
    // tau_c = (tau0 + tau1) - tau1 / (1 + (c1 A')^p), which is eq. 13 (fit/laws.cpp's logistic) with
    // sigma_min = tau0 + tau1 (fixed), sigma_max = tau0 and x0 = 1/c1
    FitOptions r = o;
    r.x_column = "a_fluid_shear_Pa";
    r.y_column = "strength_Pa";
    r.fixed = {{"sigma_min", anchor_high_Pa}};
    try {
      f.reduced = fit_law("logistic", t, r);
      f.has_reduced = true;
      f.anchored = true;
      f.used = "eq. 15 with τ2 = 0 and τ0 + τ1 = τc(k = 0)";
      f.high = {anchor_high_Pa, 0.0, anchor_high_Pa, anchor_high_Pa, true};
      f.low = derive(f.reduced, param(1), kLevelWidth * R, false);
      f.c1 = derive(f.reduced, [](const std::vector<double>& th) { return 1.0 / th[2]; }, kLogWidth, true);
      f.p = derive(f.reduced, param(3), 0, false);
      if (std::isfinite(f.p.lo95)) f.p.identified = f.p.hi95 - f.p.lo95 < kExponentWidth * std::abs(f.p.value);
      f.c2 = derive(f.full, param(std::size_t(kC2)), kLogWidth, true);
      f.c2.identified = false;
      return f;
    } catch (const FitError&) {
      // too few points: the fit below, without the anchor
    }
  }
  if (!exp_term) {
    // the data do not carry the exp term: eq. 15 with tau2 = 0 (c2 then has no effect and is fixed)
    FitOptions r = o;
    r.fixed = {{"tau2", 0.0}, {"c2", 1.0 / xmax}};
    try {
      f.reduced = fit_law("shear", t, r);
      f.has_reduced = true;
      f.used = "eq. 15 with τ2 = 0";
      src = &f.reduced;
      f.low = derive(f.reduced, low, kLevelWidth * R, false);
      f.high = derive(f.reduced, high, kLevelWidth * R, false);
    } catch (const FitError&) {
      // too few points for the reduced fit too: the full fit's values stand, flagged unidentified
    }
  }
  f.c1 = derive(*src, param(std::size_t(kC1)), kLogWidth, true);
  f.p = derive(*src, param(std::size_t(kP)), 0, false);
  if (std::isfinite(f.p.lo95)) f.p.identified = f.p.hi95 - f.p.lo95 < kExponentWidth * std::abs(f.p.value);
  f.c2 = derive(f.full, param(std::size_t(kC2)), kLogWidth, true);
  f.c2.identified = f.c2.identified && exp_term;
  return f;
}

}  // namespace hca::fit
