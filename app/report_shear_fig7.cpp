// Fig. 7 of `hca report` (app/report_shear.hpp): tau_c against A' for several normal stresses
// (panel a) or layer widths (panel b), each curve normalised by the run with k = 0 of the same
// sigma_N, L0/L, fluid boundary and rate; the noise floor from the curve run at a second rate; eq. 15
// per curve with bootstrap intervals; and the paper's open question: how tau0 + tau1, tau0 + tau2,
// c1, c2, p and A'_crit depend on sigma_N and L0/L (power laws fitted over the levels), and whether
// they differ between the two boundary variants.
#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>
#include <gsl/gsl_fit.h>
#include <nlohmann/json.hpp>

#include "app/report_shear.hpp"
#include "fit/report.hpp"

namespace hca::cli {

using shear::Curve;
using shear::Row;

namespace {

bool fig7_applies(const ReportContext& c) {
  if (!shear::is_shear_study(c)) return false;
  const auto rows = shear::rows_of(c);
  std::vector<Row> wet;
  for (const Row& r : rows)
    if (!r.undrained) wet.push_back(r);
  return shear::one_interface(rows) && shear::levels(wet, &Row::a_prime_Pa).size() >= 2 &&
         (shear::levels(wet, &Row::sigma_n_Pa).size() >= 2 || shear::levels(wet, &Row::width_fraction).size() >= 2);
}

struct Norm {  // a curve normalised by its k = 0 run
  const Curve* curve = nullptr;
  std::vector<double> a, n;  // A', tau_c / tau_c(k = 0)
  double at(double a_prime) const {
    for (std::size_t i = 0; i < a.size(); ++i)
      if (shear::same(a[i], a_prime)) return n[i];
    return NAN;
  }
};

// log Q = log C + m log s, weighted by the relative errors; the covariance scaled by the reduced
// chi-square (as the fitter does without per-point sigma). Returns {m, se_m, C, n}.
struct Power {
  double m = NAN, se = NAN, C = NAN;
  std::size_t n = 0;
};
Power power_law(const std::vector<double>& s, const std::vector<double>& q, const std::vector<double>& dq) {
  std::vector<double> x, y, w;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (q[i] > 0 && s[i] > 0 && std::isfinite(q[i])) {
      x.push_back(std::log(s[i]));
      y.push_back(std::log(q[i]));
      const double rel = std::isfinite(dq[i]) && dq[i] > 0 ? dq[i] / q[i] : 0.0;
      w.push_back(rel > 0 ? 1.0 / (rel * rel) : 1.0);
    }
  Power p;
  p.n = x.size();
  if (p.n < 3) return p;
  double c0, c1, cov00, cov01, cov11, chisq;
  gsl_fit_wlinear(x.data(), 1, w.data(), 1, y.data(), 1, x.size(), &c0, &c1, &cov00, &cov01, &cov11, &chisq);
  p.m = c1;
  p.se = std::sqrt(cov11 * chisq / double(p.n - 2));
  p.C = std::exp(c0);
  return p;
}

void fig7_write(ReportContext& c) {
  const auto rows = shear::rows_of(c);
  const auto curves = shear::curves_of(rows);
  std::vector<Row> wet;
  for (const Row& r : rows)
    if (!r.undrained) wet.push_back(r);
  const bool by_sigma = shear::levels(wet, &Row::sigma_n_Pa).size() >= shear::levels(wet, &Row::width_fraction).size();
  const char* panel = by_sigma ? "7a" : "7b";
  const std::string level_name = by_sigma ? "σN" : "L0/L";
  auto level_of = [&](const Curve& k) { return by_sigma ? k.sigma_n_Pa : k.width_fraction; };
  auto level_text = [&](double v) {
    return by_sigma ? fmt::format("σN = {:g} MPa", v / 1e6) : fmt::format("L0/L = {:.3g}", v);
  };
  // the main rate: the one most curves have
  std::map<double, int> by_rate;
  for (const auto& k : curves) ++by_rate[k.rate_1_s];
  const double main_rate =
      std::max_element(by_rate.begin(), by_rate.end(), [](auto& a, auto& b) { return a.second < b.second; })->first;
  std::vector<std::string> boundaries;
  for (const auto& k : curves)
    if (std::find(boundaries.begin(), boundaries.end(), k.boundary) == boundaries.end()) boundaries.push_back(k.boundary);

  c.md << fmt::format("## Fig. {}: τc/τc(k = 0) against A' for several {}\n\n", panel,
                      by_sigma ? "normal stresses" : "layer widths");
  c.md << fmt::format(
      "{} curves ({} runs); each normalised by the run with k = 0 of the same σN, L0/L, surfaces and rate (an "
      "independent run, not the curve's last point). Main rate {:g} 1/s; fluid boundary of the surfaces: {}.\n\n",
      curves.size(), rows.size(), main_rate, fmt::join(boundaries, ", "));

  std::vector<Norm> norms;
  for (const auto& k : curves) {
    if (!k.undrained) continue;
    Norm n;
    n.curve = &k;
    for (const Row* r : k.points) {
      n.a.push_back(r->a_prime_Pa);
      n.n.push_back(r->tau_Pa / k.undrained->tau_Pa);
    }
    norms.push_back(n);
  }
  const auto A = shear::levels(wet, &Row::a_prime_Pa);

  // the table of normalised values
  c.md << "| curve | τc(k = 0) (MPa) |";
  for (double a : A) c.md << fmt::format(" {:.3g} |", a / 1e6);
  c.md << "\n|---|---|";
  for (std::size_t i = 0; i < A.size(); ++i) c.md << "---|";
  c.md << "\n";
  for (const auto& n : norms) {
    c.md << fmt::format("| {} | {:.3f} |", n.curve->label(), n.curve->undrained->tau_Pa / 1e6);
    for (double a : A) {
      const double v = n.at(a);
      c.md << (std::isfinite(v) ? fmt::format(" {:.4f} |", v) : " – |");
    }
    c.md << "\n";
  }
  c.md << "\n(columns: A' in MPa; values τc/τc(k = 0))\n\n";

  // the noise floor: curves with a twin at another rate (same level, width, boundary)
  double noise = 0;
  std::string noise_of;
  for (const auto& a : norms)
    for (const auto& b : norms)
      if (&a < &b && a.curve->boundary == b.curve->boundary && shear::same(a.curve->sigma_n_Pa, b.curve->sigma_n_Pa) &&
          shear::same(a.curve->width_fraction, b.curve->width_fraction) && !shear::same(a.curve->rate_1_s, b.curve->rate_1_s))
        for (double x : A)
          if (const double d = std::abs(a.at(x) - b.at(x)); std::isfinite(d) && d > noise) {
            noise = d;
            noise_of = fmt::format("{} against {:g} 1/s at A' = {:.3g} MPa", a.curve->label(), b.curve->rate_1_s, x / 1e6);
          }
  // spread across the levels at the smallest and at A' nearest 1e5 MPa, per boundary, main rate
  const double a_small = A.front();
  double a_merge = A.front();
  for (double a : A)
    if (std::abs(std::log(a / 1e11)) < std::abs(std::log(a_merge / 1e11))) a_merge = a;
  nlohmann::json checks = nlohmann::json::array();
  c.md << fmt::format("**Against the noise floor.** The rate-to-rate spread of the normalised values is {:.4f} ({}).\n\n",
                      noise, noise_of.empty() ? "no curve has a twin at a second rate" : noise_of);
  c.md << "| surfaces | spread over the levels at the smallest A' | ratio to the noise floor | merge at A' | max/min − 1 there | amplitude 1 − τc/τc(k = 0) at the smallest A', by level |\n|---|---|---|---|---|---|\n";
  for (const auto& bnd : boundaries) {
    std::vector<std::pair<double, double>> small, merge;  // (level, value)
    for (const auto& n : norms)
      if (n.curve->boundary == bnd && shear::same(n.curve->rate_1_s, main_rate)) {
        small.push_back({level_of(*n.curve), n.at(a_small)});
        merge.push_back({level_of(*n.curve), n.at(a_merge)});
      }
    if (small.size() < 2) continue;
    std::sort(small.begin(), small.end());
    auto span = [](const std::vector<std::pair<double, double>>& v, bool ratio) {
      double lo = INFINITY, hi = -INFINITY;
      for (auto& [l, x] : v)
        if (std::isfinite(x)) {
          lo = std::min(lo, x);
          hi = std::max(hi, x);
        }
      return ratio ? hi / lo - 1 : hi - lo;
    };
    const double ds = span(small, false), dm = span(merge, true);
    std::string amp;
    bool falls = true, rises = true;
    for (std::size_t i = 0; i < small.size(); ++i) {
      amp += fmt::format("{}{}: {:.3f}", i ? ", " : "", level_text(small[i].first), 1 - small[i].second);
      if (i) {
        falls = falls && small[i].second > small[i - 1].second;
        rises = rises && small[i].second < small[i - 1].second;
      }
    }
    c.md << fmt::format("| {} | {:.4f} | {} | {:.3g} MPa | {} | {} ({}) |\n", bnd, ds,
                        noise > 0 ? fmt::format("{:.1f}", ds / noise) : "–", a_merge / 1e6, pct(dm, 2), amp,
                        falls ? "falls as the level rises" : rises ? "rises with the level" : "not monotonic");
    checks.push_back({{"boundary", bnd},
                      {"spread_small", ds},
                      {"noise_floor", noise},
                      {"differs_3x_noise", noise > 0 && ds > 3 * noise},
                      {"a_prime_merge_Pa", a_merge},
                      {"merge_ratio_minus_1", dm},
                      {"merge_within_5pct", dm < 0.05},
                      {"amplitude_falls_with_level", falls},
                      {"amplitude_rises_with_level", rises}});
  }
  c.summary["fig7"]["panel"] = panel;
  c.summary["fig7"]["checks"] = checks;
  c.md << "\n**Against the paper** (Fig. 7: the curves merge at A' ~ 10⁵ MPa and diverge at small A', with an amplitude "
          "that falls with σN).\n\n| surfaces | merge within 5 % at A' ≈ 10⁵ MPa | diverge at small A' (over 3× the noise "
          "floor) | amplitude against the level |\n|---|---|---|---|\n";
  for (const auto& k : checks)
    c.md << fmt::format("| {} | {} ({}) | {} | {} |\n", k["boundary"].get<std::string>(),
                        k["merge_within_5pct"].get<bool>() ? "yes" : "no", pct(k["merge_ratio_minus_1"].get<double>(), 2),
                        k["differs_3x_noise"].get<bool>() ? "yes" : "no",
                        k["amplitude_falls_with_level"].get<bool>()  ? (by_sigma ? "falls with σN, as in the paper" : "falls as L0/L rises")
                        : k["amplitude_rises_with_level"].get<bool>() ? (by_sigma ? "rises with σN, unlike the paper" : "rises with L0/L")
                                                                      : "not monotonic");
  c.md << "\n";

  // figure: one panel per boundary
  nlohmann::json pans = nlohmann::json::array();
  std::vector<double> lv;
  for (const auto& n : norms) lv.push_back(level_of(*n.curve));
  std::sort(lv.begin(), lv.end());
  lv.erase(std::unique(lv.begin(), lv.end(), shear::same), lv.end());
  const char* colors[] = {"tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown", "tab:pink", "tab:gray"};

  // eq. 15 per curve
  std::map<const Curve*, shear::Eq15> fits;
  std::map<const Curve*, shear::FitLine> lines;  // the line drawn (the selected fit, checked against the points)
  for (const auto& n : norms)
    if (n.curve->points.size() >= 8) {
      const auto& f = fits.emplace(n.curve, shear::fit_eq15(*n.curve, 200)).first->second;
      const auto& l = lines.emplace(n.curve, shear::fit_line(f, *n.curve, 160)).first->second;
      auto rec = l.record;
      rec["figure"] = c.name + "-fig" + panel;
      if (!shear::same(n.curve->rate_1_s, main_rate)) {  // the second rate's curve is drawn as points only
        rec["drawn"] = false;
        rec["why_not_drawn"] = "the second rate: points only";
      }
      c.summary["drawn_fits"].push_back(rec);
    }

  for (const auto& bnd : boundaries) {
    nlohmann::json ss = nlohmann::json::array();
    for (const auto& n : norms) {
      if (n.curve->boundary != bnd) continue;
      const std::size_t li = std::lower_bound(lv.begin(), lv.end(), level_of(*n.curve) * (1 - 1e-9)) - lv.begin();
      const bool second = !shear::same(n.curve->rate_1_s, main_rate);
      nlohmann::json s = {{"x", nlohmann::json::array()}, {"y", n.n}};
      for (double a : n.a) s["x"].push_back(a / 1e6);
      s["label"] = level_text(level_of(*n.curve)) + (second ? fmt::format(", {:g} 1/s", n.curve->rate_1_s) : "");
      const bool fitted = fits.count(n.curve) > 0;
      s["style"] = second ? (fitted ? "s" : "s--") : (fitted ? "o" : "o-");
      s["color"] = colors[li % 8];
      if (second) s["mfc"] = "none";
      ss.push_back(s);
      if (const auto it = lines.find(n.curve); it != lines.end() && it->second.drawn && !second) {
        const auto& l = it->second;
        nlohmann::json f = {{"x", nlohmann::json::array()}, {"y", nlohmann::json::array()}, {"label", nullptr},
                            {"style", "-"}, {"color", colors[li % 8]}, {"lw", 1.0}};
        for (std::size_t i = 0; i < l.a_Pa.size(); ++i) {
          f["x"].push_back(l.a_Pa[i] / 1e6);
          f["y"].push_back(l.tau_Pa[i] / n.curve->undrained->tau_Pa);
        }
        ss.push_back(f);
      }
    }
    pans.push_back({{"title", fmt::format("{} surfaces", bnd)},
                    {"x_label", "A' = η ε̇ L²/(4k) [MPa]"},
                    {"y_label", "τc / τc(k = 0)"},
                    {"logx", true},
                    {"legend_loc", "upper left"},
                    {"hlines", {{{"y", 1.0}, {"label", "k = 0"}}}},
                    {"series", ss}});
  }
  nlohmann::json spec = {{"title", fmt::format("Fig. {} ({}): normalised shear strength{}", panel, c.name,
                                               fits.empty() ? "" : "; lines: eq. 15 per curve (the fit the rule selects)")},
                         {"ncols", 2},
                         {"panel_size", {5.6, 4.4}},
                         {"panels", pans}};
  c.figure(c.name + "-fig" + panel, spec,
           fmt::format("Fig. {}: τc/τc(k = 0) against A' by {}, one panel per fluid boundary of the surfaces (open: the "
                       "second rate)",
                       panel, level_name));
  for (const auto& n : norms)
    if (const auto it = lines.find(n.curve); it != lines.end() && shear::same(n.curve->rate_1_s, main_rate))
      if (const auto note = shear::fit_line_note(it->second); !note.empty()) c.md << note << "\n\n";

  if (fits.empty()) {
    c.md << "Eq. 15 is not fitted: its six parameters need at least 8 values of A' per curve (the full study has them).\n\n";
    return;
  }
  // eq. 15 per curve
  c.md << "### Eq. 15 per curve\n\nτc = τ0 + τ1/(1 + (c1 A')^(−p)) + τ2 exp(−c2 A') on each curve's points (absolute τc). "
       << fit::eq15_identifiability_rule()
       << " Where τ2 or c2 is not identified (no rise at small A' to carry the exp term), the limits, c1 and p come from "
          "the fit with τ2 = 0 (the column `from`).\n\n"
          "| curve | τ0 + τ1 (MPa) | τc(k = 0) | τ0 + τ2 (MPa) | smallest A' τc | c1 (1/MPa) | p | c2 (1/MPa) | A'_crit (MPa) | not identified (six-parameter fit) | from |\n"
          "|---|---|---|---|---|---|---|---|---|---|---|\n";
  auto dv = [](const shear::Derived& d, double sc, int dig) {
    return fmt::format("{}{}", pm(d.value / sc, d.error / sc, 1.0, dig), d.identified ? "" : "*");
  };
  for (const auto& n : norms) {
    const auto it = fits.find(n.curve);
    if (it == fits.end()) continue;
    const auto& f = it->second;
    c.md << fmt::format("| {} | {} | {:.3f} | {} | {:.3f} | {} | {} | {} | {} | {} | {} |\n", n.curve->label(),
                        f.anchored ? std::string("held at τc(k = 0)") : dv(f.high, 1e6, 4), n.curve->undrained->tau_Pa / 1e6, dv(f.low, 1e6, 4),
                        n.curve->points.front()->tau_Pa / 1e6, dv(f.c1, 1e-6, 3), dv(f.p, 1, 3), dv(f.c2, 1e-6, 3),
                        std::isfinite(f.crit.value) ? dv(f.crit, 1e6, 3) : "none",
                        f.unidentified.empty() ? "–" : fmt::format("{}", fmt::join(f.unidentified, ", ")), f.used);
    c.summary["fig7"]["fits"][n.curve->label()] = {
        {"full", fit::to_json(f.full)},
        {"used", f.used},
        {"identified", f.identified},
        {"unidentified", f.unidentified},
        {"tau_high_Pa", {f.high.value, f.high.error, f.high.identified}},
        {"tau_low_Pa", {f.low.value, f.low.error, f.low.identified}},
        {"c1_per_Pa", {f.c1.value, f.c1.error, f.c1.identified}},
        {"p", {f.p.value, f.p.error, f.p.identified}},
        {"c2_per_Pa", {f.c2.value, f.c2.error, f.c2.identified}},
        {"a_prime_crit_Pa", {f.crit.value, f.crit.error, f.crit.identified}}};
  }
  c.md << "\n(* not identified by the rule above; errors are the bootstrap standard deviation.)\n\n";

  // the dependence on the level: power laws over the main-rate curves, per boundary
  c.md << fmt::format("### How the parameters depend on {}\n\nQ = C·({})^m fitted in log–log over the levels at {:g} 1/s "
                      "(weighted by each value's relative error, the error scaled by the reduced χ²); only identified "
                      "values enter, and a row needs three. The seed suggests (L0/L)^0.55 and (L0/L)^2 for two of them, "
                      "signs uncertain.\n\n"
                      "| surfaces | quantity | exponent m | C | levels used |\n|---|---|---|---|---|\n",
                      level_name, by_sigma ? "σN/MPa" : "L0/L", main_rate);
  struct Q {
    const char* name;
    const shear::Derived shear::Eq15::*member;
    double scale;
  };
  const Q qs[] = {{"τ0 + τ1 (MPa)", &shear::Eq15::high, 1e6}, {"τ0 + τ2 (MPa)", &shear::Eq15::low, 1e6},
                  {"c1 (1/MPa)", &shear::Eq15::c1, 1e-6},     {"p", &shear::Eq15::p, 1.0},
                  {"c2 (1/MPa)", &shear::Eq15::c2, 1e-6},     {"A'_crit (MPa)", &shear::Eq15::crit, 1e6}};
  std::map<std::string, std::map<std::string, std::map<double, std::pair<double, double>>>> per;  // bnd -> q -> level
  for (const auto& bnd : boundaries)
    for (const Q& q : qs) {
      std::vector<double> s, v, e;
      for (const auto& n : norms) {
        const auto it = fits.find(n.curve);
        if (n.curve->boundary != bnd || !shear::same(n.curve->rate_1_s, main_rate) || it == fits.end()) continue;
        const shear::Derived& d = it->second.*q.member;
        if (!d.identified || !std::isfinite(d.value)) continue;
        s.push_back(by_sigma ? level_of(*n.curve) / 1e6 : level_of(*n.curve));
        v.push_back(d.value / q.scale);
        e.push_back(d.error / q.scale);
        per[bnd][q.name][level_of(*n.curve)] = {d.value / q.scale, d.error / q.scale};
      }
      const Power p = power_law(s, v, e);
      c.md << fmt::format("| {} | {} | {} | {} | {} |\n", bnd, q.name,
                          std::isfinite(p.m) ? pm(p.m, p.se, 1.0, 3) : "–", std::isfinite(p.C) ? fmt::format("{:.4g}", p.C) : "–",
                          p.n);
      c.summary["fig7"]["dependence"][bnd][q.name] = {{"m", p.m}, {"se", p.se}, {"C", p.C}, {"n", p.n}};
    }
  // the measured plateaus (no fit): the k = 0 run and the smallest A', by level
  for (const auto& bnd : boundaries)
    for (int which = 0; which < 2; ++which) {
      std::vector<double> s, v, e;
      for (const auto& n : norms) {
        if (n.curve->boundary != bnd || !shear::same(n.curve->rate_1_s, main_rate) || n.curve->points.empty()) continue;
        s.push_back(by_sigma ? level_of(*n.curve) / 1e6 : level_of(*n.curve));
        v.push_back((which ? n.curve->points.front()->tau_Pa : n.curve->undrained->tau_Pa) / 1e6);
        e.push_back(0.0);
      }
      const Power p = power_law(s, v, e);
      const char* name = which ? "measured τc at the smallest A' (MPa)" : "measured τc(k = 0) (MPa)";
      c.md << fmt::format("| {} | {} | {} | {} | {} |\n", bnd, name, std::isfinite(p.m) ? pm(p.m, p.se, 1.0, 3) : "–",
                          std::isfinite(p.C) ? fmt::format("{:.4g}", p.C) : "–", p.n);
      c.summary["fig7"]["dependence"][bnd][name] = {{"m", p.m}, {"se", p.se}, {"C", p.C}, {"n", p.n}};
    }
  // the two boundary variants, level by level
  if (boundaries.size() == 2) {
    c.md << fmt::format("\n**The two boundary variants** ({} against {}): the difference of each quantity in units of "
                        "its combined error, level by level (|z| > 2: they differ; Δ: the plain difference of a quantity without an error).\n\n| quantity |",
                        boundaries[1], boundaries[0]);
    for (double l : lv) c.md << fmt::format(" {} |", level_text(l));
    c.md << "\n|---|";
    for (std::size_t i = 0; i < lv.size(); ++i) c.md << "---|";
    c.md << "\n";
    for (const Q& q : qs) {
      c.md << fmt::format("| {} |", q.name);
      for (double l : lv) {
        auto& a = per[boundaries[0]][q.name];
        auto& b = per[boundaries[1]][q.name];
        auto ia = a.find(l), ib = b.find(l);
        if (ia == a.end() || ib == b.end()) {
          c.md << " – |";
          continue;
        }
        const double d = ib->second.first - ia->second.first,
                     e = std::sqrt(ia->second.second * ia->second.second + ib->second.second * ib->second.second);
        // a quantity without an error (the anchored tau0 + tau1, measured): the difference itself
        c.md << (e > 0 ? fmt::format(" {:+.1f} |", d / e) : fmt::format(" Δ = {:+.3g} |", d));
      }
      c.md << "\n";
    }
  }
  c.md << "\n";
}

}  // namespace

std::vector<ReportSection> shear_fig7_report_sections() { return {{"shear", "fig7", fig7_applies, fig7_write}}; }

}  // namespace hca::cli
