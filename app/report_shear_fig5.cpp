// Fig. 5a, 5b and Fig. 6 of `hca report` (app/report_shear.hpp): tau_c against A' at each rate with
// eq. 15 per rate, the interior minimum or its absence against three times the rate-to-rate spread
// and the continuum limit; the pore-pressure and mean-stress profiles across the layer (the store's
// `profiles` table) nearest 0.82, 0.89 and 0.96 of the fracture strain at A'_crit.
#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/report_shear.hpp"
#include "fit/report.hpp"
#include "sweep/query.hpp"

namespace hca::cli {

using shear::kColors;
using shear::Row;
using shear::series;

// ------------------------------------------------------------------------------------------------
// Fig. 5a: tau_c against A'; Fig. 5b and Fig. 6: profiles across the layer
// ------------------------------------------------------------------------------------------------

namespace {

bool fig5_applies(const ReportContext& c) {
  if (!shear::is_shear_study(c)) return false;
  const auto rows = shear::rows_of(c);
  std::vector<Row> wet;
  for (const Row& r : rows)
    if (!r.undrained) wet.push_back(r);
  return shear::one_interface(rows) && shear::levels(wet, &Row::a_prime_Pa).size() >= 4 &&
         shear::levels(rows, &Row::sigma_n_Pa).size() == 1 &&
         shear::levels(rows, &Row::width_fraction).size() == 1 &&
         std::all_of(rows.begin(), rows.end(), [&](const Row& r) { return r.boundary == rows.front().boundary; });
}

struct Profile {
  std::string label;
  double strain = 0;
  std::vector<double> y, p, mean;
};

std::vector<Profile> profiles_of(const ReportContext& c, const std::string& run_id) {
  sweep::Store store(c.db, sweep::Store::Mode::read);
  std::vector<Profile> v;
  for (sweep::StoredProfile& p : sweep::run_profiles(store, run_id))
    v.push_back({std::move(p.label), p.strain, std::move(p.position), std::move(p.pore_pressure),
                 std::move(p.sigma_mean)});
  return v;
}

// The layer's mean of a profile column: rows within the layer's half-width of the centre.
double layer_mean(const Profile& p, const std::vector<double>& col, const Row& r) {
  if (p.y.empty()) return NAN;
  const double yc = 0.5 * (p.y.front() + p.y.back()), spacing = (p.y.back() - p.y.front()) / double(p.y.size() - 1);
  double s = 0;
  int k = 0;
  for (std::size_t i = 0; i < p.y.size(); ++i)
    if (std::abs(p.y[i] - yc) < 0.5 * r.layer_rows * spacing) {
      s += col[i];
      ++k;
    }
  return k ? s / k : NAN;
}

void fig5_write(ReportContext& c) {
  const auto rows = shear::rows_of(c);
  auto curves = shear::curves_of(rows);
  std::sort(curves.begin(), curves.end(), [](const auto& a, const auto& b) { return a.rate_1_s > b.rate_1_s; });
  const Row& r0 = rows.front();
  std::string rates;
  for (const auto& k : curves) rates += fmt::format("{}{:g}", rates.empty() ? "" : ", ", k.rate_1_s);
  c.md << fmt::format(
      "## Fig. 5a: shear strength against A' = η ε̇ L²/(4k)\n\n"
      "σN = {:g} MPa, L0/L = {:.4f} ({} rows of {} spacings), `{}` surfaces, h = {:g} GPa, Y0 = {:g} MPa, b = {:g}, "
      "`{}` rule; rates {} 1/s (k scaled with the rate so that A' is the same); {} runs.\n\n",
      r0.sigma_n_Pa / 1e6, r0.width_fraction, r0.layer_rows, r0.spacings, r0.boundary, r0.hardening_Pa / 1e9,
      r0.yield_Pa / 1e6, r0.b, r0.rule, rates, rows.size());

  // the mean curve over rates and the spread between rates at equal A'
  const auto A = shear::levels([&] {
    std::vector<Row> w;
    for (const Row& r : rows)
      if (!r.undrained) w.push_back(r);
    return w;
  }(), &Row::a_prime_Pa);
  std::vector<double> mean(A.size(), 0.0);
  double spread = 0, spread_A = NAN;
  for (std::size_t i = 0; i < A.size(); ++i) {
    std::vector<double> v;
    for (const auto& k : curves)
      for (const Row* r : k.points)
        if (shear::same(r->a_prime_Pa, A[i])) v.push_back(r->tau_Pa);
    for (double x : v) mean[i] += x;
    mean[i] /= double(v.size());
    if (v.size() > 1) {
      const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
      if ((*hi - *lo) / mean[i] > spread) {
        spread = (*hi - *lo) / mean[i];
        spread_A = A[i];
      }
    }
  }
  // an interior minimum of the mean curve: depth = min(highest left, highest right) - value
  double depth = 0;
  std::size_t imin = 0;
  for (std::size_t i = 1; i + 1 < A.size(); ++i) {
    const double l = *std::max_element(mean.begin(), mean.begin() + i), r = *std::max_element(mean.begin() + i + 1, mean.end());
    const double d = (std::min(l, r) - mean[i]) / mean[i];
    if (d > depth) {
      depth = d;
      imin = i;
    }
  }
  // with one rate there is no spread to judge a dip by: a dip is then named, not called a minimum
  const bool two_rates = curves.size() > 1;
  const bool minimum = two_rates && depth > 3 * spread && imin > 0;
  const double fall = (mean.back() - mean.front()) / mean.back();

  // the continuum limit (model.md 11c item 18) was computed for the former layer only: h = 2 GPa,
  // Y0 = 21.7 MPa, sigma_N = 41.7 MPa; at another layer it is neither tabulated nor drawn
  const bool continuum = shear::same(r0.hardening_Pa, 2e9) && shear::same(r0.yield_Pa, 21.7e6) &&
                         std::abs(r0.sigma_n_Pa - 41.7e6) < 1e3;
  c.md << "| A' (MPa) |";
  for (const auto& k : curves) c.md << fmt::format(" τc at {:g} 1/s (MPa) | first failure (MPa) |", k.rate_1_s);
  c.md << (continuum ? " spread between rates | continuum (MPa) |\n|---|" : " spread between rates |\n|---|");
  for (std::size_t k = 0; k < curves.size(); ++k) c.md << "---|---|";
  c.md << (continuum ? "---|---|\n" : "---|\n");
  for (std::size_t i = 0; i < A.size(); ++i) {
    c.md << fmt::format("| {:.4g} |", A[i] / 1e6);
    std::vector<double> v;
    for (const auto& k : curves) {
      const Row* hit = nullptr;
      for (const Row* r : k.points)
        if (shear::same(r->a_prime_Pa, A[i])) hit = r;
      if (hit) {
        c.md << fmt::format(" {:.3f} | {:.3f} |", hit->tau_Pa / 1e6, hit->first_Pa / 1e6);
        v.push_back(hit->tau_Pa);
      } else {
        c.md << " – | – |";
      }
    }
    std::string sp = "–";
    if (v.size() > 1) sp = fmt::format("{:.2f} %", 100 * (*std::max_element(v.begin(), v.end()) - *std::min_element(v.begin(), v.end())) / mean[i]);
    std::string cont = "–";
    for (const auto& p : shear::continuum_fig5())
      if (shear::same(p.x, A[i])) cont = fmt::format("{:.1f}", p.tau_Pa / 1e6);
    c.md << (continuum ? fmt::format(" {} | {} |\n", sp, cont) : fmt::format(" {} |\n", sp));
  }
  c.md << "| k = 0 |";
  for (const auto& k : curves)
    c.md << (k.undrained ? fmt::format(" {:.3f} | {:.3f} |", k.undrained->tau_Pa / 1e6, k.undrained->first_Pa / 1e6) : " – | – |");
  c.md << " | |\n\n";

  // eq. 15 per rate, and the line each figure draws (the selected fit, checked against the points)
  std::vector<shear::Eq15> fits;
  std::map<std::size_t, shear::FitLine> lines;  // curve index -> its drawn line
  for (std::size_t k = 0; k < curves.size(); ++k) {
    if (curves[k].points.size() < 8) continue;
    fits.push_back(shear::fit_eq15(curves[k], 200));
    c.summary["fig5"]["fits"][fmt::format("{:g}", curves[k].rate_1_s)] = fit::to_json(fits.back().full);
    lines.emplace(k, shear::fit_line(fits.back(), curves[k], 200));
    auto rec = lines.at(k).record;
    rec["figure"] = c.name + "-fig5a";
    c.summary["drawn_fits"].push_back(rec);
  }
  const std::string spread_text =
      two_rates ? fmt::format("The spread between the rates at equal A' is at most {:.2f} % (at A' = {:.3g} MPa).",
                              100 * spread, spread_A / 1e6)
                : std::string("One rate only: no rate-to-rate spread to judge a dip by.");
  c.md << fmt::format(
      "**Minimum.** {} {}\n\n", spread_text,
      !two_rates && depth > 0
          ? fmt::format("The deepest dip of the curve is {:.3f} % at A' = {:.3g} MPa; whether it is a minimum needs a "
                        "second rate.", 100 * depth, A[imin] / 1e6)
      : minimum ? fmt::format("The mean curve has an interior minimum at A' = {:.3g} MPa, {:.2f} % deep: {:.1f} times that spread.",
                            A[imin] / 1e6, 100 * depth, depth / spread)
              : fmt::format("The curve has {}: τc falls monotonically, by {:.1f} %, from A' = {:.3g} MPa to {:.3g} MPa and then "
                            "stays level, {}. The "
                            "study shows none at its resolution ({} row spacings, {} layer rows) and at {}; docs/results.md "
                            "sets the resolutions side by side.",
                            depth > 0 ? fmt::format("no interior minimum deeper than three times that spread (the "
                                                    "deepest dip is {:.3f} %)", 100 * depth)
                                      : std::string("no interior minimum and no dip at all"),
                            100 * fall, A.back() / 1e6, A.front() / 1e6,
                            continuum ? "as the continuum limit of ../shared/spec/model.md sec. 11c item 18 does (its values "
                                        "are in the table; they apply at h = 2 GPa, L0/L = 0.052, σN = 41.7 MPa)"
                                      : "as the continuum limit of ../shared/spec/model.md sec. 11c item 18 does at the "
                                        "former layer (h = 2 GPa, Y0 = 21.7 MPa; it was not computed for this one)",
                            r0.spacings, r0.layer_rows, two_rates ? fmt::format("each of its rates (the fastest {:.0f}× the slowest)",
                                                    curves.front().rate_1_s / curves.back().rate_1_s)
                                      : fmt::format("its one rate, {:g} 1/s", curves.front().rate_1_s)));
  c.summary["fig5"]["rate_spread"] = spread;
  c.summary["fig5"]["interior_minimum"] = minimum;
  c.summary["fig5"]["deepest_dip"] = depth;
  c.summary["fig5"]["fall_small_to_large"] = fall;
  if (minimum) c.summary["fig5"]["a_prime_min_data_Pa"] = A[imin];

  if (!fits.empty()) {
    c.md << "### Eq. 15 per rate\n\nτc = τ0 + τ1/(1 + (c1 A')^(−p)) + τ2 exp(−c2 A'), fitted by `hca fit` (docs/fit.md) to "
            "each rate's points; errors one standard error. "
         << fit::eq15_identifiability_rule() << "\n\n";
    for (std::size_t k = 0, j = 0; k < curves.size(); ++k) {
      if (curves[k].points.size() < 8) continue;
      const auto& f = fits[j++];
      c.md << fmt::format("**{:g} 1/s** (R² = {:.4f}):\n\n{}\n", curves[k].rate_1_s, f.full.quality.r2, shear::eq15_table(f));
      c.md << fmt::format(
          "Limits of the six-parameter fit: τ0 + τ1 (A' → ∞) = {} MPa against the k = 0 run's {} MPa; τ0 + τ2 (A' → 0) = "
          "{} MPa against the smallest A's {:.3f} MPa. A'_crit: {}.{}\n\n",
          pm(f.high_full.value, f.high_full.error, 1e6),
          curves[k].undrained ? fmt::format("{:.3f}", curves[k].undrained->tau_Pa / 1e6) : std::string("–"),
          pm(f.low_full.value, f.low_full.error, 1e6), curves[k].points.front()->tau_Pa / 1e6,
          std::isfinite(f.crit.value) ? fmt::format("{} MPa, 95 % [{:.3g}, {:.3g}]{}", pm(f.crit.value, f.crit.error, 1e6, 3),
                                                   f.crit.lo95 / 1e6, f.crit.hi95 / 1e6,
                                                   f.crit.identified ? "" : " (not identified)")
                                     : "none (the fitted law has no interior minimum)",
          f.has_reduced ? fmt::format(" From {}: τ0 + τ2 = {} MPa, c1 = {} 1/MPa, p = {}.", f.used,
                                      pm(f.low.value, f.low.error, 1e6), pm(f.c1.value * 1e6, f.c1.error * 1e6, 1.0, 3),
                                      pm(f.p.value, f.p.error, 1.0, 3))
                        : std::string());
      c.summary["fig5"]["a_prime_crit"][fmt::format("{:g}", curves[k].rate_1_s)] =
          {{"value_Pa", f.crit.value}, {"error_Pa", f.crit.error}, {"identified", f.crit.identified}};
      c.summary["fig5"]["unidentified"][fmt::format("{:g}", curves[k].rate_1_s)] = f.unidentified;
    }
  }

  // figure 5a
  {
    nlohmann::json ss = nlohmann::json::array();
    for (std::size_t k = 0; k < curves.size(); ++k) {
      std::vector<double> x, y;
      for (const Row* r : curves[k].points) {
        x.push_back(r->a_prime_Pa);
        y.push_back(r->tau_Pa);
      }
      ss.push_back(series(x, y, 1e6, 1e6, fmt::format("{:g} 1/s", curves[k].rate_1_s), k ? "s" : "o", kColors[k]));
      if (const auto it = lines.find(k); it != lines.end() && it->second.drawn)
        ss.push_back(series(it->second.a_Pa, it->second.tau_Pa, 1e6, 1e6,
                            fmt::format("{}, {:g} 1/s", it->second.used, curves[k].rate_1_s), k ? "--" : "-", kColors[k]));
    }
    if (continuum) {
      std::vector<double> x, y;
      for (const auto& p : shear::continuum_fig5()) {
        x.push_back(p.x);
        y.push_back(p.tau_Pa);
      }
      ss.push_back(series(x, y, 1e6, 1e6, "continuum limit (model.md 11c item 18)", "^", "tab:green"));
    }
    nlohmann::json hl = nlohmann::json::array();
    if (!curves.empty() && curves.front().undrained)
      hl.push_back({{"y", curves.front().undrained->tau_Pa / 1e6}, {"label", fmt::format("k = 0: {:.2f} MPa", curves.front().undrained->tau_Pa / 1e6)}});
    nlohmann::json spec = {{"title", fmt::format("Fig. 5a ({}): σN = {:g} MPa, L0/L = {:.3f}, {} row spacings", c.name,
                                                 r0.sigma_n_Pa / 1e6, r0.width_fraction, r0.spacings)},
                           {"panel_size", {6.4, 4.4}},
                           {"panels", {{{"x_label", "A' = η ε̇ L²/(4k) [MPa]"},
                                        {"y_label", "shear strength τc [MPa]"},
                                        {"logx", true},
                                        {"legend_loc", "upper left"},
                                        {"hlines", hl},
                                        {"series", ss}}}}};
    c.figure(c.name + "-fig5a", spec, "Fig. 5a: τc against A' at each rate, eq. 15 fitted per rate, the continuum limit");
    for (const auto& [k, l] : lines)
      if (!l.drawn) c.md << shear::fit_line_note(l) << "\n\n";
  }

  // Fig. 5b and Fig. 6: profiles at the fastest rate
  const auto& fast = curves.front();
  const Row* ref = nullptr;  // the run whose fracture strain sets the profile strains
  if (minimum) {
    for (const Row* r : fast.points)
      if (shear::same(r->a_prime_Pa, A[imin])) ref = r;
  } else {
    for (const Row* r : fast.points)
      if (!ref || std::abs(std::log(r->a_prime_Pa / 2e7)) < std::abs(std::log(ref->a_prime_Pa / 2e7))) ref = r;
  }
  if (!ref) return;
  const double eps_c = ref->strain_at_peak;
  const double targets[3] = {2e11, 2e7, 2e6};
  const double fractions[3] = {0.82, 0.89, 0.96};
  struct Pick {
    const Row* run = nullptr;
    Profile prof[3];
  };
  std::vector<Pick> picks;
  for (double t : targets) {
    const Row* best = nullptr;
    for (const Row* r : fast.points)
      if (!best || std::abs(std::log(r->a_prime_Pa / t)) < std::abs(std::log(best->a_prime_Pa / t))) best = r;
    if (!best || std::any_of(picks.begin(), picks.end(), [&](const Pick& p) { return p.run == best; })) continue;
    Pick p;
    p.run = best;
    const auto all = profiles_of(c, best->run_id);
    for (int f = 0; f < 3; ++f)
      for (const auto& q : all)
        if (p.prof[f].y.empty() || std::abs(q.strain - fractions[f] * eps_c) < std::abs(p.prof[f].strain - fractions[f] * eps_c))
          p.prof[f] = q;
    picks.push_back(std::move(p));
  }
  // every drawn profile within 0.05 of its target fraction of eps_c^min, else none is drawn
  bool dense = !picks.empty();
  for (const auto& pk : picks)
    for (int f = 0; f < 3; ++f)
      dense = dense && !pk.prof[f].y.empty() && std::abs(pk.prof[f].strain / eps_c - fractions[f]) <= 0.05;
  if (!dense) {
    c.md << "Fig. 5b and Fig. 6 are not drawn: the stored profiles do not come within 0.05 ε_c^min of 0.82, 0.89 and "
            "0.96 ε_c^min (set `output.profile_every_strain`, e.g. 1e-4, to write them densely).\n\n";
    return;
  }
  c.md << fmt::format(
      "## Fig. 5b and Fig. 6: pore pressure and mean stress across the layer\n\n"
      "At {:g} 1/s; ε_c^min = {:.4f} % is the fracture strain (shear strain at the peak) at A' = {:.3g} MPa ({}). Profiles "
      "are written every `output.profile_every_strain` of shear strain and the nearest to 0.82, 0.89 and 0.96 ε_c^min "
      "are drawn (their actual fractions are in the table).\n\n"
      "| A' (MPa) | fraction of ε_c^min drawn | layer pore pressure (MPa) | blocks' pore pressure next to the layer (MPa) | "
      "layer mean stress (MPa) |\n|---|---|---|---|---|\n",
      fast.rate_1_s, 100 * eps_c, ref->a_prime_Pa / 1e6,
      minimum ? "the curve's minimum" : "the A' nearest 20 MPa, the paper's A'_crit: our curve has no minimum");
  nlohmann::json pan5 = nlohmann::json::array(), ss6 = nlohmann::json::array(), checks = nlohmann::json::array();
  const double L_mm = 1e3 * r0.height_m;
  const double half_mm = 0.5 * r0.layer_rows * L_mm / r0.spacings;
  for (std::size_t k = 0; k < picks.size(); ++k) {
    const auto& pk = picks[k];
    nlohmann::json ss = nlohmann::json::array();
    for (int f = 0; f < 3; ++f) {
      const Profile& q = pk.prof[f];
      if (q.y.empty()) continue;
      const double lp = layer_mean(q, q.p, *pk.run), lm = layer_mean(q, q.mean, *pk.run);
      const double blocks = q.p[q.p.size() / 2 - r0.layer_rows / 2 - 1];  // the first block row below the layer
      c.md << fmt::format("| {:.3g} | {:.3f} | {:.3f} | {:.3f} | {:.3f} |\n", pk.run->a_prime_Pa / 1e6, q.strain / eps_c,
                          lp / 1e6, blocks / 1e6, lm / 1e6);
      checks.push_back({{"a_prime_Pa", pk.run->a_prime_Pa}, {"fraction", q.strain / eps_c}, {"layer_pore_pressure_Pa", lp},
                        {"layer_mean_stress_Pa", lm}});
      ss.push_back(series(q.p, q.y, 1e6, 1e-3, fmt::format("{:.2f} ε_c^min", q.strain / eps_c), "-", kColors[f]));
      if (f == 2) ss6.push_back(series(q.mean, q.y, 1e6, 1e-3, fmt::format("A' = {:.3g} MPa", pk.run->a_prime_Pa / 1e6), "-", kColors[k]));
    }
    pan5.push_back({{"title", fmt::format("A' = {:.3g} MPa", pk.run->a_prime_Pa / 1e6)},
                    {"x_label", "pore pressure P [MPa]"},
                    {"y_label", "y across the sample [mm]"},
                    {"hlines", {{{"y", 0.5 * L_mm - half_mm}, {"label", "layer"}}, {{"y", 0.5 * L_mm + half_mm}, {"label", ""}}}},
                    {"series", ss}});
  }
  c.summary["fig5"]["profiles"] = checks;
  c.summary["fig5"]["eps_c_min"] = eps_c;
  // the paper: the layer's pore pressure at large A' falls (to zero); below that at small A'
  // at the latest strain drawn (0.96 eps_c^min) of the largest and of the smallest A'
  auto at_last = [&](const Pick& pk) { return layer_mean(pk.prof[2], pk.prof[2].p, *pk.run); };
  const double p_large = at_last(picks.front()), p_small = at_last(picks.back());
  c.summary["fig5"]["layer_pressure_large_below_small"] = p_large < p_small;
  c.md << fmt::format(
      "\nAt 0.96 ε_c^min the layer's pore pressure is {:.2f} MPa at A' = {:.3g} MPa and {:.2f} MPa at A' = {:.3g} MPa: "
      "{}. The paper has it fall to zero in the layer at large A'; ours {}.\n\n",
      p_large / 1e6, picks.front().run->a_prime_Pa / 1e6, p_small / 1e6, picks.back().run->a_prime_Pa / 1e6,
      p_large < p_small ? "lower at large A', as in the paper" : "not lower at large A' (unlike the paper)",
      p_large <= 0.05e6 ? "does too" : fmt::format("stays at {:.2f} MPa (no cavitation at h = {:g} GPa: the dilatancy is too small "
                                                   "to empty the pores)", p_large / 1e6, r0.hardening_Pa / 1e9));
  {
    std::string crit = "none";
    for (const auto& [rate, v] : c.summary["fig5"]["a_prime_crit"].items())
      if (v["value_Pa"].is_number() && std::isfinite(v["value_Pa"].get<double>()))
        crit = fmt::format("{:.3g} MPa from the fit at {} 1/s", v["value_Pa"].get<double>() / 1e6, rate);
    c.md << "**Against the paper.**\n\n| feature | paper | ours |\n|---|---|---|\n";
    c.md << fmt::format("| τc falls as A' decreases from the undrained limit (region I) | yes | {} ({:+.1f} % from A' = {:.3g} to {:.3g} MPa) |\n",
                        fall > 3 * spread ? "yes" : "no", -100 * fall, A.back() / 1e6, A.front() / 1e6);
    c.md << fmt::format("| an interior minimum, then a rise at small A' (region II) | yes, A'_crit ≈ 20 MPa | {} |\n",
                        minimum ? fmt::format("yes: {:.2f} % deep at A' = {:.3g} MPa; A'_crit {}", 100 * depth, A[imin] / 1e6, crit)
                        : two_rates ? fmt::format("no (deepest dip {:.3f} %, the rate spread {:.2f} %){}", 100 * depth, 100 * spread,
                                                  continuum ? "; the continuum limit has none either" : "")
                                    : fmt::format("{} (deepest dip {:.3f} %; one rate){}", depth > 0 ? "not decided" : "no",
                                                  100 * depth, continuum ? "; the continuum limit has none" : ""));
    c.md << fmt::format("| the layer's pore pressure at large A' | falls to zero | {:.2f} MPa at 0.96 ε_c^min ({:.2f} MPa at small A') |\n\n",
                        p_large / 1e6, p_small / 1e6);
  }
  nlohmann::json spec5 = {{"title", fmt::format("Fig. 5b ({}): pore pressure across the layer, {:g} 1/s", c.name, fast.rate_1_s)},
                          {"ncols", 3},
                          {"panel_size", {4.0, 4.2}},
                          {"panels", pan5}};
  c.figure(c.name + "-fig5b", spec5, "Fig. 5b: pore pressure against y at 0.82, 0.89 and 0.96 of ε_c^min for three A' (dashed: the layer's faces)");
  nlohmann::json spec6 = {{"title", fmt::format("Fig. 6 ({}): mean stress across the layer at 0.96 ε_c^min", c.name)},
                          {"panel_size", {5.2, 4.4}},
                          {"panels", {{{"x_label", "mean stress σ_mean [MPa] (tension positive)"},
                                       {"y_label", "y across the sample [mm]"},
                                       {"hlines", {{{"y", 0.5 * L_mm - half_mm}, {"label", "layer"}}, {{"y", 0.5 * L_mm + half_mm}, {"label", ""}}}},
                                       {"series", ss6}}}}};
  c.figure(c.name + "-fig6", spec6, "Fig. 6: mean stress against y at 0.96 ε_c^min for three A'");
}

}  // namespace

std::vector<ReportSection> shear_fig5_report_sections() { return {{"shear", "fig5", fig5_applies, fig5_write}}; }

}  // namespace hca::cli
