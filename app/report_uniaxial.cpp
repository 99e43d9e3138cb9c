// The uniaxial sections of `hca report` (app/report.hpp): a Fig. 1 panel (strength against A_fluid,
// rows at several rates, eq. 13 fitted to the peak and to the first failure, against the paper), the
// post-failure contact laws on one figure, and the Fig. 2 collapse across materials with the ranking
// of the forms of C_solid (fit/c_solid_form.hpp).
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>

#include <fmt/format.h>

#include "app/report.hpp"
#include "engine/protocol.hpp"
#include "fit/c_solid_form.hpp"
#include "sweep/query.hpp"
#include "fit/error.hpp"
#include "fit/fit_law.hpp"
#include "fit/plot.hpp"
#include "fit/report.hpp"

namespace fs = std::filesystem;

namespace hca::cli {
namespace {

// Each ok run's derived values (hca::derived_values of its stored scene), by point.
std::map<long long, nlohmann::json> derived_by_point(const ReportContext& c) {
  sweep::Store store(c.db, sweep::Store::Mode::read);
  std::map<long long, nlohmann::json> out;
  for (const sweep::StoredRun& r : sweep::study_runs(store, sweep::RunSelection::ok)) out[r.point] = derived_values(r.scene);
  return out;
}

// The paper (model.md sec. 8-9): eq. 13's exponent, and the transition "about one decade" wide.
constexpr double kPaperP = 1.8;
// Eq. 13 goes from 90 % to 10 % of its step over log10(81)/p decades of X (1.06 for p = 1.8).
double transition_decades(double p) { return std::log10(81.0) / p; }

const std::array<const char*, 7> kMaterial = {"solid.young_modulus", "solid.bulk_modulus", "solid.grain_bulk_modulus",
                                              "solid.porosity", "solid.compressive_strength",
                                              "solid.pore_pressure_factor", "fluid.bulk_modulus"};

// The material of each row: the index of its tuple of material constants.
std::vector<int> materials_of(const ReportContext& c, std::size_t* count) {
  std::map<std::vector<double>, int> ids;
  std::vector<int> out;
  std::vector<std::vector<double>> cols;
  for (const char* k : kMaterial) cols.push_back(c.table.has(k) ? c.table.column(k) : std::vector<double>());
  for (std::size_t i = 0; i < c.table.rows.size(); ++i) {
    std::vector<double> key;
    for (const auto& col : cols) key.push_back(col.empty() ? 0.0 : col[i]);
    out.push_back(ids.emplace(key, static_cast<int>(ids.size())).first->second);
  }
  if (count) *count = ids.size();
  return out;
}

double first_value(const ReportContext& c, const char* column, double fallback) {
  const auto v = c.distinct(column);
  return v.empty() ? fallback : v.front();
}

bool has_fig1_columns(const ReportContext& c) {
  return c.table.has("a_fluid_Pa") && c.table.has("strength_Pa") && c.table.has("first_failure_stress_Pa");
}

// ------------------------------------------------------------------------------------------------
// Fig. 1: one material, strength against A_fluid, a row of points per strain rate
// ------------------------------------------------------------------------------------------------

struct Curves {  // rows grouped by nominal A (the study's a_fluid, else the outcome) and by rate
  std::vector<double> A, rates;
  std::map<std::pair<std::size_t, std::size_t>, std::pair<double, double>> at;  // (iA, irate) -> (peak, first)
};

std::size_t index_of(const std::vector<double>& v, double x) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (std::abs(v[i] - x) <= 1e-9 * std::abs(x)) return i;
  return v.size();
}

Curves curves_of(const ReportContext& c, const std::vector<std::size_t>& rows) {
  Curves k;
  const std::string a_col = c.table.has("a_fluid") ? "a_fluid" : "a_fluid_Pa";
  const auto A = c.table.column(a_col), peak = c.table.column("strength_Pa"),
             ff = c.table.column("first_failure_stress_Pa");
  const auto rate = c.table.has("loading.strain_rate") ? c.table.column("loading.strain_rate")
                                                       : std::vector<double>(A.size(), 0.0);
  for (std::size_t i : rows) {
    if (index_of(k.A, A[i]) == k.A.size()) k.A.push_back(A[i]);
    if (index_of(k.rates, rate[i]) == k.rates.size()) k.rates.push_back(rate[i]);
  }
  std::sort(k.A.begin(), k.A.end());
  std::sort(k.rates.begin(), k.rates.end());
  for (std::size_t i : rows) k.at[{index_of(k.A, A[i]), index_of(k.rates, rate[i])}] = {peak[i], ff[i]};
  return k;
}

// (max - min)/mean over the rates at one A; -1 when fewer than two rates are there.
double spread_at(const Curves& k, std::size_t ia, bool first) {
  std::vector<double> v;
  for (std::size_t r = 0; r < k.rates.size(); ++r)
    if (const auto it = k.at.find({ia, r}); it != k.at.end()) v.push_back(first ? it->second.second : it->second.first);
  if (v.size() < 2) return -1;
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  double mean = 0;
  for (double x : v) mean += x;
  return (*hi - *lo) / (mean / static_cast<double>(v.size()));
}

double mean_at(const Curves& k, std::size_t ia, bool first) {
  double s = 0;
  int n = 0;
  for (std::size_t r = 0; r < k.rates.size(); ++r)
    if (const auto it = k.at.find({ia, r}); it != k.at.end()) {
      s += first ? it->second.second : it->second.first;
      ++n;
    }
  return n ? s / n : NAN;
}

// The largest inertia rate (numerics.inertia_strain_rate, mass scaling) of the stored runs' resolved
// scenes (status ok, of the section's protocol), and the slowest nominal rate: rows slower than the
// inertia rate are the inertia-rate run in stretched time (docs/model.md "Mass scaling"), so their
// agreement across rates is by construction.
std::pair<double, double> inertia_and_slowest_rate(const ReportContext& c) {
  sweep::Store store(c.db, sweep::Store::Mode::read);
  const auto inertia = sweep::scene_key_extremes(store, "numerics.inertia_strain_rate", 0.0, c.protocol);
  const auto rate = sweep::scene_key_extremes(store, "loading.strain_rate", std::nullopt, c.protocol);
  return {inertia.max.value_or(0.0), rate.min.value_or(0.0)};
}

bool fig1_applies(const ReportContext& c) {
  if (!has_fig1_columns(c) || c.text_levels("solid.post_failure").size() > 1) return false;
  std::size_t n = 0;
  materials_of(c, &n);
  return n == 1 && c.distinct("a_fluid_Pa").size() >= 4;
}

void fig1_write(ReportContext& c) {
  const double b = first_value(c, "solid.pore_pressure_factor", NAN), phi0 = first_value(c, "solid.porosity", NAN),
               sc = first_value(c, "solid.compressive_strength", NAN), eq11 = first_value(c, "sigma_min_eq11_Pa", NAN),
               W = first_value(c, "sample.width", NAN), d = first_value(c, "sample.element_size", NAN);
  std::vector<std::size_t> all(c.table.rows.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  const Curves k = curves_of(c, all);
  const std::string panel = b > 0.5 ? "1b" : "1a";
  c.md << fmt::format("## Fig. {}: strength against A_fluid (b = {:g}, φ0 = {:g})\n\n", panel, b, phi0);
  std::string rates;
  for (double r : k.rates) rates += fmt::format("{}{:g}", rates.empty() ? "" : ", ", r);
  const auto [inertia_rate, slowest] = inertia_and_slowest_rate(c);
  const bool scaled = inertia_rate > slowest && k.rates.size() > 1;
  const std::string rate_note =
      scaled ? fmt::format("the rows slower than {:g} 1/s take the skeleton inertia of {:g} 1/s (mass scaling, "
                           "`numerics.inertia_strain_rate`), the fluid each row's own rate",
                           inertia_rate, inertia_rate)
             : std::string("each row at its own nominal rate");
  c.md << fmt::format(
      "{} runs: strain rates {} 1/s ({}), {} values of A_fluid from {:.3g} to {:.3g} Pa; "
      "W = {:g} mm at W/d = {:.0f}; σc = {:.4g} MPa, eq. 11's σmin = {:.4g} MPa (outcome `sigma_min_eq11_Pa`).\n\n",
      c.table.rows.size(), rates, rate_note, k.A.size(), k.A.front(), k.A.back(), W * 1e3, W / d, sc / 1e6,
      eq11 / 1e6);
  if (scaled)
    c.md << "With mass scaling, a row at a slower rate is the inertia-rate run in stretched time: the rows agree by "
            "construction (to rounding), and their spread below is no test of quasi-staticity or of the rate "
            "collapse. That test is a study whose rows have physical inertia (e.g. the quick Fig. 1 studies) and "
            "the rate-halving check of docs/benchmarks.md.\n\n";
  c.summary["fig1"]["inertia_strain_rate"] = inertia_rate;

  // eq. 13 on the peak and on the first failure
  struct Fit {
    std::string y, what, stem;
    fit::FitResult r;
  };
  std::vector<Fit> fits = {{"strength_Pa", "peak strength (`strength_Pa`)", c.name, {}},
                           {"first_failure_stress_Pa", "first-failure stress (`first_failure_stress_Pa`)",
                            c.name + "-first-failure", {}}};
  for (auto& f : fits) {
    fit::FitOptions o;
    o.y_column = f.y;
    f.r = fit::fit_law("logistic", c.table, o);
    c.summary["fig1"]["fits"][f.y] = fit::to_json(f.r);
  }
  c.md << "### Eq. 13 fitted to the peak and to the first failure\n\n"
          "σ = σmin + (σmax − σmin)/(1 + (A/x0)^p), fitted by `hca fit` (docs/fit.md) to all rows; errors are one "
          "standard error.\n\n";
  for (auto& f : fits) {
    fit::PlotOptions po;
    po.series_column = k.rates.size() > 1 ? "loading.strain_rate" : "";
    po.out_prefix = (fs::path(c.out_dir) / f.stem).string();
    po.title = fmt::format("Fig. {} ({}): b = {:g}, φ0 = {:g}, W/d = {:.0f}; eq. 13 fitted to the {}", panel, c.name, b,
                           phi0, W / d, f.y == "strength_Pa" ? "peak" : "first failure");
    fit::FitResult r = f.r;
    r.x_label = "$A_\\mathrm{fluid} = \\dot\\varepsilon\\,\\eta\\,\\varphi_0 W^2/(4k)$ [Pa]";
    r.y_label = f.y == "strength_Pa" ? "$\\sigma_\\mathrm{comp}$ = peak axial stress [Pa]"
                                     : "stress at the first pair failure [Pa]";
    nlohmann::json spec = fit::plot_spec(r, c.table, po);
    spec["series_label"] = "$\\dot\\varepsilon$ [1/s]";
    spec["hlines"] = nlohmann::json::array(
        {{{"y", eq11}, {"label", fmt::format("eq. 11: σmin = {:.2f} MPa", eq11 / 1e6)}},
         {{"y", sc}, {"label", fmt::format("σc = {:.4g} MPa (dry)", sc / 1e6)}}});
    fit::render_plot(spec, po);
    c.figures.push_back(f.stem + ".png");
    c.figures.push_back(f.stem + ".svg");
    c.md << fmt::format("![Fig. {} {}]({}.png)\n\n*Fig. {}, {}: points by strain rate, eq. 13 fitted (red), "
                        "residuals below* ([SVG]({}.svg))\n\n",
                        panel, f.what, f.stem, panel, f.what, f.stem);
  }

  // against the paper
  const auto& P = fits[0].r;
  const auto& F = fits[1].r;
  auto par = [](const fit::FitResult& r, const char* n) { return r.param(n); };
  double worst_peak = 0, worst_first = 0, worst_peak_A = 0, worst_first_A = 0;
  for (std::size_t ia = 0; ia < k.A.size(); ++ia) {
    if (const double s = spread_at(k, ia, false); s > worst_peak) worst_peak = s, worst_peak_A = k.A[ia];
    if (const double s = spread_at(k, ia, true); s > worst_first) worst_first = s, worst_first_A = k.A[ia];
  }
  const double und_peak = mean_at(k, k.A.size() - 1, false), und_first = mean_at(k, k.A.size() - 1, true);
  const double dr_peak = mean_at(k, 0, false), dr_first = mean_at(k, 0, true);
  double dip = INFINITY, dip_A = 0, gap = 0, gap_A = 0;
  for (std::size_t ia = 0; ia < k.A.size(); ++ia) {
    const double m = mean_at(k, ia, false);
    if (m < dip) dip = m, dip_A = k.A[ia];
    if (const double g = m - mean_at(k, ia, true); g > gap) gap = g, gap_A = k.A[ia];
  }
  auto row = [&](const std::string& what, const std::string& paper, const std::string& peak, const std::string& first,
                 const std::string& diff) {
    c.md << fmt::format("| {} | {} | {} | {} | {} |\n", what, paper, peak, first, diff);
  };
  c.md << "### Against the paper\n\n| quantity | paper | fit to the peak | fit to the first failure | "
          "difference (peak; first failure) |\n|---|---|---|---|---|\n";
  const auto pP = par(P, "p"), pF = par(F, "p");
  row("p", "≈ 1.8", pm(pP.value, pP.std_error), pm(pF.value, pF.std_error),
      fmt::format("{}; {}", pct(pP.value / kPaperP - 1, 0), pct(pF.value / kPaperP - 1, 0)));
  const auto nP = par(P, "sigma_min"), nF = par(F, "sigma_min");
  row("σmin (MPa)", fmt::format("{:.2f} (eq. 11, b = {:g})", eq11 / 1e6, b), pm(nP.value, nP.std_error, 1e6),
      pm(nF.value, nF.std_error, 1e6), fmt::format("{}; {}", pct(nP.value / eq11 - 1), pct(nF.value / eq11 - 1)));
  const auto xP = par(P, "sigma_max"), xF = par(F, "sigma_max");
  row("σmax (MPa)", fmt::format("≈ σc = {:.4g}", sc / 1e6), pm(xP.value, xP.std_error, 1e6),
      pm(xF.value, xF.std_error, 1e6), fmt::format("{}; {}", pct(xP.value / sc - 1), pct(xF.value / sc - 1)));
  const auto oP = par(P, "x0"), oF = par(F, "x0");
  row("x0 (MPa of A_fluid)", "eq. 12 (unreadable; model.md sec. 8)", pm(oP.value, oP.std_error, 1e6, 3),
      pm(oF.value, oF.std_error, 1e6, 3), "—");
  row("transition, 90 % → 10 % of the step (decades of A)", "about one decade (1.06 for p = 1.8)",
      fmt::format("{:.2f}", transition_decades(pP.value)), fmt::format("{:.2f}", transition_decades(pF.value)),
      fmt::format("{:+.2f}; {:+.2f} decades", transition_decades(pP.value) - transition_decades(kPaperP),
                  transition_decades(pF.value) - transition_decades(kPaperP)));
  if (k.rates.size() > 1)
    row(scaled ? "rows at different rates: largest spread (by construction: mass scaling)"
               : "rows at different rates: largest spread (max − min)/mean at equal A",
        "one curve",
        fmt::format("{:.3f} % (A = {:.3g} Pa)", 100 * worst_peak, worst_peak_A),
        fmt::format("{:.3f} % (A = {:.3g} Pa)", 100 * worst_first, worst_first_A), "—");
  row(fmt::format("undrained end, A = {:.3g} Pa (MPa, mean over rates)", k.A.back()),
      fmt::format("{:.2f} (eq. 11)", eq11 / 1e6), fmt::format("{:.3f}", und_peak / 1e6),
      fmt::format("{:.3f}", und_first / 1e6), fmt::format("{}; {}", pct(und_peak / eq11 - 1), pct(und_first / eq11 - 1)));
  row(fmt::format("drained end, A = {:.3g} Pa (MPa)", k.A.front()), fmt::format("σc = {:.4g}", sc / 1e6),
      fmt::format("{:.3f}", dr_peak / 1e6), fmt::format("{:.3f}", dr_first / 1e6),
      fmt::format("{}; {}", pct(dr_peak / sc - 1), pct(dr_first / sc - 1)));
  row("R²", "", fmt::format("{:.4f}", P.quality.r2), fmt::format("{:.4f}", F.quality.r2), "");
  c.md << "\n";

  // where we differ, in words and numbers
  c.md << "**Where this differs from the paper, and by how much:**\n\n";
  auto differs = [](const fit::ParamResult& p, double ref, double tol) {
    return std::abs(p.value - ref) > std::max(2 * (std::isfinite(p.std_error) ? p.std_error : 0.0), tol * std::abs(ref));
  };
  int n_diff = 0;
  for (const auto* f : {&fits[0], &fits[1]}) {
    const auto p = f->r.param("p"), smin = f->r.param("sigma_min"), smax = f->r.param("sigma_max");
    const std::string on = f->y == "strength_Pa" ? "the peak" : "the first failure";
    if (differs(p, kPaperP, 0.05)) {
      c.md << fmt::format("- p on {} is {} against ≈ 1.8 ({}; the transition spans {:.2f} decades of A instead of "
                          "about one).\n",
                          on, pm(p.value, p.std_error), pct(p.value / kPaperP - 1, 0), transition_decades(p.value));
      ++n_diff;
    }
    if (differs(smin, eq11, 0.002)) {
      c.md << fmt::format("- σmin on {} is {} MPa, {} from eq. 11's {:.2f} MPa ({:.1f} % of the step σc − σmin).\n", on,
                          pm(smin.value, smin.std_error, 1e6), pct(smin.value / eq11 - 1), eq11 / 1e6,
                          100 * (smin.value - eq11) / (sc - eq11));
      ++n_diff;
    }
    if (differs(smax, sc, 0.002)) {
      c.md << fmt::format("- σmax on {} is {} MPa, {} from σc.\n", on, pm(smax.value, smax.std_error, 1e6),
                          pct(smax.value / sc - 1));
      ++n_diff;
    }
  }
  if (dip < eq11) {
    c.md << fmt::format("- The peak dips below eq. 11 at intermediate A: {:.3f} MPa at A = {:.3g} Pa ({}), then climbs "
                        "back towards the undrained end; the exact 1D limit of the model shows the same dip "
                        "(docs/results.md).\n",
                        dip / 1e6, dip_A, pct(dip / eq11 - 1));
    ++n_diff;
  }
  if (und_first / eq11 - 1 < -0.002) {
    c.md << fmt::format("- At the largest A ({:.3g} Pa) the first failure stays {} from eq. 11: the lateral faces' end "
                        "elements are held at P0 whatever k is (a drained rim one element wide, docs/model.md "
                        "\"Fluid boundaries\"), which halves with d.\n",
                        k.A.back(), pct(und_first / eq11 - 1));
    ++n_diff;
  }
  if (und_peak / eq11 - 1 > 0.002) {
    c.md << fmt::format("- At the largest A the peak (mean over the rates) is {} above eq. 11, with a spread of {:.2f} % "
                        "between the rates: a row reloads after its first failure there (the data below).\n",
                        pct(und_peak / eq11 - 1), 100 * std::max(0.0, spread_at(k, k.A.size() - 1, false)));
    ++n_diff;
  }
  if (gap > 0.01 * sc) {
    c.md << fmt::format("- Peak and first failure part: the peak exceeds the first failure by up to {:.2f} MPa (A = "
                        "{:.3g} Pa), because after the centre fails the drained rim keeps carrying load (model.md "
                        "sec. 11.14).\n",
                        gap / 1e6, gap_A);
    ++n_diff;
  }
  if (n_diff == 0) c.md << "- Nothing beyond the fits' errors.\n";
  c.md << "\n";

  // which curve is the paper's sigma_comp: the one with p nearer 1.8 and the rows at different rates on one curve
  {
    const double dp_peak = std::abs(pP.value / kPaperP - 1), dp_first = std::abs(pF.value / kPaperP - 1);
    // with mass scaling the rows agree by construction: only p decides
    const bool p_first = dp_first < dp_peak,
               spread_first = scaled ? p_first : (worst_first < worst_peak || k.rates.size() < 2);
    c.md << fmt::format(
        "**Which curve is the paper's σcomp.** The paper's curve has p ≈ 1.8 and one curve for all rates. "
        "p: {} on the peak, {} on the first failure ({} and {} from 1.8){}. ",
        pm(pP.value, pP.std_error, 1.0, 3), pm(pF.value, pF.std_error, 1.0, 3), pct(pP.value / kPaperP - 1, 0),
        pct(pF.value / kPaperP - 1, 0),
        k.rates.size() > 1 ? fmt::format("; the largest spread between rates at equal A: {:.3f} % on the peak, {:.3f} % on "
                                         "the first failure",
                                         100 * worst_peak, 100 * worst_first)
                           : std::string());
    if (std::abs(pP.value - pF.value) < 2 * std::hypot(pP.std_error, pF.std_error) && gap <= 0.01 * sc)
      c.md << "The two curves agree within their errors here, so the question does not arise for this panel.\n\n";
    else if (p_first && spread_first)
      c.md << "Both measures point to the **first-failure stress**: it is the curve that behaves as the paper's "
              "σcomp does.\n\n";
    else if (!p_first && !spread_first)
      c.md << "Both measures point to the **peak**.\n\n";
    else
      c.md << "The measures disagree (one favours each curve); both are reported.\n\n";
    c.summary["fig1"]["sigma_comp_reading"] = p_first && spread_first ? "first_failure" : (!p_first && !spread_first ? "peak" : "mixed");
  }

  // the data
  c.md << "### The data (MPa)\n\n| A_fluid (Pa) | peak";
  for (double r : k.rates) c.md << fmt::format(" {:g}", r);
  c.md << " 1/s | first failure";
  for (double r : k.rates) c.md << fmt::format(" {:g}", r);
  c.md << " 1/s | spread peak / first |\n|---|---|---|---|\n";
  for (std::size_t ia = 0; ia < k.A.size(); ++ia) {
    std::string pk, fs_;
    for (std::size_t r = 0; r < k.rates.size(); ++r) {
      const auto it = k.at.find({ia, r});
      pk += fmt::format("{}{}", r ? " / " : "", it == k.at.end() ? std::string("—") : fmt::format("{:.3f}", it->second.first / 1e6));
      fs_ += fmt::format("{}{}", r ? " / " : "",
                         it == k.at.end() ? std::string("—") : fmt::format("{:.3f}", it->second.second / 1e6));
    }
    const double s1 = spread_at(k, ia, false), s2 = spread_at(k, ia, true);
    c.md << fmt::format("| {:.3g} | {} | {} | {} |\n", k.A[ia], pk, fs_,
                        s1 < 0 ? std::string("—") : fmt::format("{:.3f} % / {:.3f} %", 100 * s1, 100 * s2));
  }
  c.md << "\n";
  c.summary["fig1"]["b"] = b;
  c.summary["fig1"]["sigma_min_eq11_Pa"] = eq11;
  c.summary["fig1"]["sigma_c_Pa"] = sc;
  c.summary["fig1"]["rate_spread_peak"] = worst_peak;
  c.summary["fig1"]["rate_spread_first_failure"] = worst_first;
  c.summary["fig1"]["undrained_end_peak_Pa"] = und_peak;
  c.summary["fig1"]["undrained_end_first_failure_Pa"] = und_first;
  c.summary["fig1"]["transition_decades_peak"] = transition_decades(pP.value);
}

// ------------------------------------------------------------------------------------------------
// The post-failure contact laws: one figure, one curve per option
// ------------------------------------------------------------------------------------------------

bool post_failure_applies(const ReportContext& c) {
  return has_fig1_columns(c) && c.text_levels("solid.post_failure").size() > 1;
}

void post_failure_write(ReportContext& c) {
  const auto levels = c.text_levels("solid.post_failure");
  const double b = first_value(c, "solid.pore_pressure_factor", NAN), sc = first_value(c, "solid.compressive_strength", NAN),
               eq11 = first_value(c, "sigma_min_eq11_Pa", NAN), rate = first_value(c, "loading.strain_rate", NAN);
  c.md << fmt::format("## What a broken pair carries: `solid.post_failure` (b = {:g}, ε̇ = {:g} 1/s)\n\n", b, rate);
  c.md << "The peak includes the load carried after the first pair breaks, so it depends on the post-failure contact "
          "law; the first failure does not. One curve per option: `effective` (compression and friction on the "
          "effective stress, the default), `total` (on the total stress), `none` (a broken pair carries nothing).\n\n";
  nlohmann::json series = nlohmann::json::array();
  const char* colors[] = {"tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple"};
  std::map<std::string, Curves> by;
  for (std::size_t l = 0; l < levels.size(); ++l) {
    std::vector<std::size_t> rows;
    for (std::size_t i = 0; i < c.table.rows.size(); ++i)
      if (c.text_at("solid.post_failure", i) == levels[l]) rows.push_back(i);
    const Curves k = curves_of(c, rows);
    by[levels[l]] = k;
    nlohmann::json x = nlohmann::json::array(), yp = nlohmann::json::array(), yf = nlohmann::json::array();
    for (std::size_t ia = 0; ia < k.A.size(); ++ia) {
      x.push_back(k.A[ia]);
      yp.push_back(mean_at(k, ia, false) / 1e6);
      yf.push_back(mean_at(k, ia, true) / 1e6);
    }
    series.push_back({{"x", x}, {"y", yp}, {"label", "peak, " + levels[l]}, {"style", "o-"}, {"color", colors[l % 5]}});
    series.push_back({{"x", x}, {"y", yf}, {"label", "first failure, " + levels[l]}, {"style", "x--"},
                      {"color", colors[l % 5]}, {"ms", 6.0}, {"lw", 1.0}});
  }
  nlohmann::json panel = {{"title", ""},
                          {"x_label", "$A_\\mathrm{fluid}$ [Pa]"},
                          {"y_label", "axial stress [MPa]"},
                          {"logx", true},
                          {"series", series},
                          {"hlines", nlohmann::json::array({{{"y", eq11 / 1e6}, {"label", fmt::format("eq. 11: {:.2f} MPa", eq11 / 1e6)}},
                                                            {{"y", sc / 1e6}, {"label", fmt::format("σc = {:.4g} MPa", sc / 1e6)}}})}};
  c.figure(c.name, {{"title", fmt::format("{}: peak and first failure by post-failure contact law (b = {:g}, ε̇ = {:g} 1/s)", c.name, b, rate)},
                    {"panels", {panel}}, {"panel_size", {7.5, 5.0}}},
           "Peak (solid) and first-failure stress (dashed) against A_fluid, one colour per `solid.post_failure`");
  c.md << "| A_fluid (Pa) |";
  for (const auto& l : levels) c.md << fmt::format(" peak `{}` |", l);
  for (const auto& l : levels) c.md << fmt::format(" first failure `{}` |", l);
  c.md << "\n|---|";
  for (std::size_t i = 0; i < 2 * levels.size(); ++i) c.md << "---|";
  c.md << "\n";
  const Curves& k0 = by[levels.front()];
  for (std::size_t ia = 0; ia < k0.A.size(); ++ia) {
    c.md << fmt::format("| {:.3g} |", k0.A[ia]);
    for (bool first : {false, true})
      for (const auto& l : levels) {
        const Curves& k = by[l];
        const std::size_t j = index_of(k.A, k0.A[ia]);
        c.md << (j == k.A.size() ? std::string(" — |") : fmt::format(" {:.3f} |", mean_at(k, j, first) / 1e6));
      }
    c.md << "\n";
  }
  // how far apart the options are
  double peak_range = 0, first_range = 0, at_peak = 0;
  for (std::size_t ia = 0; ia < k0.A.size(); ++ia) {
    std::vector<double> p, f;
    for (const auto& l : levels) {
      const Curves& k = by[l];
      const std::size_t j = index_of(k.A, k0.A[ia]);
      if (j == k.A.size()) continue;
      p.push_back(mean_at(k, j, false));
      f.push_back(mean_at(k, j, true));
    }
    if (p.size() < 2) continue;
    const double rp = (*std::max_element(p.begin(), p.end()) - *std::min_element(p.begin(), p.end())) / sc;
    const double rf = (*std::max_element(f.begin(), f.end()) - *std::min_element(f.begin(), f.end())) / sc;
    if (rp > peak_range) peak_range = rp, at_peak = k0.A[ia];
    first_range = std::max(first_range, rf);
  }
  c.md << fmt::format("\nThe options move the peak by up to {:.2f} % of σc (A = {:.3g} Pa) and the first failure by up "
                      "to {:.3f} % of σc.\n\n",
                      100 * peak_range, at_peak, 100 * first_range);
  c.summary["post_failure"] = {{"levels", levels}, {"peak_range_of_sigma_c", peak_range},
                               {"first_failure_range_of_sigma_c", first_range}};
}

// ------------------------------------------------------------------------------------------------
// Fig. 2: the collapse across materials and the forms of C_solid
// ------------------------------------------------------------------------------------------------

bool collapse_applies(const ReportContext& c) {
  if (!has_fig1_columns(c)) return false;
  std::size_t n = 0;
  materials_of(c, &n);
  return n >= 3;
}

void collapse_write(ReportContext& c) {
  // a material whose runs did not all end ok (e.g. stopped at run.max_strain before failing) has no
  // complete curve: it is left out, and named
  std::string left_out;
  {
    std::size_t n0 = 0;
    const std::vector<int> m0 = materials_of(c, &n0);
    std::map<int, std::size_t> count;
    for (int m : m0) ++count[m];
    std::size_t full = 0;
    for (const auto& [m, k] : count) full = std::max(full, k);
    fit::Table kept = c.table;
    kept.rows.clear();
    kept.lines.clear();
    for (std::size_t i = 0; i < c.table.rows.size(); ++i) {
      if (count[m0[i]] == full) {
        kept.rows.push_back(c.table.rows[i]);
        if (i < c.table.lines.size()) kept.lines.push_back(c.table.lines[i]);
      }
    }
    for (const auto& [m, k] : count)
      if (k < full) {
        std::size_t i = 0;
        while (m0[i] != m) ++i;
        left_out += fmt::format("{}E = {:.3g} GPa, σc = {:.4g} MPa, b = {:.3g} ({} of {} runs ok)", left_out.empty() ? "" : "; ",
                                c.table.column("solid.young_modulus")[i] / 1e9,
                                c.table.column("solid.compressive_strength")[i] / 1e6,
                                c.table.column("solid.pore_pressure_factor")[i], k, full);
      }
    c.table = kept;
  }
  std::size_t n_mat = 0;
  const std::vector<int> mat = materials_of(c, &n_mat);
  c.md << fmt::format("## Fig. 2: the collapse across {} materials\n\n", n_mat);
  if (!left_out.empty())
    c.md << fmt::format("Left out, because not all of their runs ended ok (the runs by status above say why): {}.\n\n",
                        left_out);
  c.summary["fig2"]["left_out"] = left_out;
  c.md << "Eq. 13 in X = A_fluid C_solid / B0 (B0 = 1 Pa^½) fitted to all runs at once, for each form of C_solid "
          "(`hca fit STUDY --law c_solid`, docs/fit.md): the two seed readings of eq. 12 (model.md sec. 8) and the "
          "data-driven product of powers over E, K, K_fl, σc, a, φ0, b with the stress exponents constrained to sum "
          "to −½. The free form contains both readings, so it is ranked by the residual on held-out materials "
          "(k-fold cross-validation, whole materials held out) and by BIC, not by the in-sample residual.\n\n";
  struct Ranking {
    std::string y, norm;
    fit::CSolidFormResult r;
  };
  std::vector<Ranking> rk = {{"strength_Pa", "eq11", {}}, {"strength_Pa", "plateaus", {}},
                             {"first_failure_stress_Pa", "eq11", {}}, {"first_failure_stress_Pa", "plateaus", {}}};
  for (auto& x : rk) {
    fit::CSolidFormOptions o;
    o.y_column = x.y;
    o.normalize = x.norm;
    try {
      x.r = fit::rank_c_solid_forms(c.table, o);
    } catch (const fit::FitError& e) {  // too few materials or points for the free form: said, not fatal
      c.md << fmt::format("The forms of C_solid cannot be ranked on these runs ({}): {}.\n\n", x.y, e.what());
      c.summary["fig2"]["error"] = e.what();
      return;
    }
    c.summary["fig2"][x.y + ":" + x.norm] = fit::to_json(x.r);
  }
  c.md << "### Scores of the forms\n\ncv_rms: root-mean-square residual on held-out materials; rms: in sample "
          "(dof-corrected); both in units of the normalised strength (the step from σmin to σc is 1).\n\n"
          "| y | normalised by | form | cv_rms | rms | ΔBIC | p | rank (held out / BIC) |\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& x : rk)
    for (const auto& f : x.r.forms)
      c.md << fmt::format("| {} | {} | `{}` | {:.4f} | {:.4f} | {:.1f} | {} | {} / {} |\n", x.y,
                          x.norm == "eq11" ? "eq. 11 and σc" : "its own plateaus", f.name, f.cv_rms, f.rms, f.delta_bic,
                          pm(f.fit.param("p").value, f.fit.param("p").std_error, 1.0, 3), f.rank_cv, f.rank_bic);
  c.md << "\n### Exponents of the data-driven form (± one standard error)\n\n| y | normalised by |";
  const std::array<const char*, 7> q = {"young_modulus", "bulk_modulus", "fluid_bulk_modulus", "compressive_strength",
                                        "biot", "porosity", "pore_pressure_factor"};
  const std::array<const char*, 7> qs = {"E", "K", "K_fl", "σc", "a", "φ0", "b"};
  for (const char* s : qs) c.md << fmt::format(" {} |", s);
  c.md << "\n|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& x : rk)
    for (const auto& f : x.r.forms) {
      if (!f.fitted_exponents) continue;
      c.md << fmt::format("| {} | {} |", x.y, x.norm);
      for (const char* n : q) c.md << fmt::format(" {} |", pm(f.exponents.at(n), f.exponent_stderr.at(n), 1.0, 3));
      c.md << "\n";
    }
  c.md << "| seed reading | `elast_strength` | 1 | −1 | 0 | −½ | 1 | ⅔ | 1 |\n"
          "| seed reading | `alternative` | 2 | −3 | 0 | +½ | 1 | −1 | 1 |\n\n"
          "K is the paper's modulus, 3 × the true bulk modulus (laws-common/hca/laws_common/c_solid.hpp); the factor only moves x0. "
          "The σc exponent follows from the constraint (its error from the covariance).\n\n";

  // verdict on the main ranking (peak, eq. 11)
  for (const auto& x : {rk[0], rk[2]}) {
    const auto& best = x.r.forms.front();
    double seeds_best = INFINITY;
    for (const auto& f : x.r.forms)
      if (!f.fitted_exponents) seeds_best = std::min(seeds_best, f.cv_rms);
    if (best.fitted_exponents)
      c.md << fmt::format("- **{}, normalised by eq. 11**: the data-driven form beats both seed readings on held-out "
                          "materials: cv_rms {:.4f} against {:.4f} for the better reading ({:.0f} % lower).\n",
                          x.y, best.cv_rms, seeds_best, 100 * (1 - best.cv_rms / seeds_best));
    else
      c.md << fmt::format("- **{}, normalised by eq. 11**: the data-driven form does **not** beat the seed reading "
                          "`{}` on held-out materials (cv_rms {:.4f} against {:.4f}): its extra exponents do not "
                          "generalise to unseen materials with this design.\n",
                          x.y, best.name, [&] {
                            for (const auto& f : x.r.forms)
                              if (f.fitted_exponents) return f.cv_rms;
                            return std::numeric_limits<double>::quiet_NaN();
                          }(), best.cv_rms);
  }
  c.md << "\n";

  // figures: normalised strength against A_fluid alone, the primary seed reading, the best form
  auto panel_of = [&](const fit::CSolidFormResult& r, const fit::CSolidForm* f, const std::string& title) {
    nlohmann::json x = nlohmann::json::array(), y = nlohmann::json::array(), col = nlohmann::json::array();
    const auto bcol = c.table.column("solid.pore_pressure_factor");
    for (std::size_t i = 0; i < r.y.size(); ++i) {
      x.push_back(f ? f->fit.x[i] : r.a_fluid[i]);
      y.push_back(r.y[i]);
      col.push_back(bcol[r.rows[i]]);
    }
    nlohmann::json series = nlohmann::json::array(
        {{{"x", x}, {"y", y}, {"c", col}, {"cmap", "viridis"}, {"clabel", "b"}, {"ms", 4.0}, {"vmin", 0.0}, {"vmax", 1.0}}});
    if (f) {
      const auto [lo, hi] = std::minmax_element(f->fit.x.begin(), f->fit.x.end());
      std::vector<double> g(200);
      for (std::size_t i = 0; i < g.size(); ++i)
        g[i] = std::exp(std::log(*lo) + (std::log(*hi) - std::log(*lo)) * static_cast<double>(i) / 199.0);
      series.push_back({{"x", g}, {"y", fit::evaluate(f->fit, g)}, {"style", "-"}, {"color", "tab:red"},
                        {"label", fmt::format("eq. 13, p = {:.2f}; held-out rms {:.3f}", f->fit.param("p").value, f->cv_rms)}});
    }
    return nlohmann::json{{"title", title},
                          {"x_label", f ? "$A_\\mathrm{fluid}\\,C_\\mathrm{solid}/B_0$ [-]" : "$A_\\mathrm{fluid}$ [Pa]"},
                          {"y_label", r.normalization == "eq11" ? "$(\\sigma-\\sigma_\\mathrm{min})/(\\sigma_c-\\sigma_\\mathrm{min})$ [-]"
                                                                : "$(\\sigma-\\sigma_\\mathrm{undr})/(\\sigma_\\mathrm{dr}-\\sigma_\\mathrm{undr})$ [-]"},
                          {"logx", true},
                          {"series", series},
                          {"legend_loc", "lower left"}};
  };
  auto find = [](const fit::CSolidFormResult& r, const std::string& name) -> const fit::CSolidForm* {
    for (const auto& f : r.forms)
      if (f.name == name) return &f;
    return nullptr;
  };
  for (std::size_t yi : {std::size_t(0), std::size_t(2)}) {
    nlohmann::json panels = nlohmann::json::array();
    for (std::size_t ni : {yi, yi + 1}) {
      const auto& r = rk[ni].r;
      const std::string nn = rk[ni].norm == "eq11" ? "by eq. 11 and σc" : "by its own plateaus";
      panels.push_back(panel_of(r, nullptr, "against A_fluid alone, normalised " + nn));
      panels.push_back(panel_of(r, find(r, "elast_strength"), "seed reading elast_strength, normalised " + nn));
      const auto* best = &r.forms.front();
      if (best->name == "elast_strength") best = find(r, "power_law");
      panels.push_back(panel_of(r, best, best->name + ", normalised " + nn));
    }
    const std::string what = rk[yi].y == "strength_Pa" ? "peak strength" : "first-failure stress";
    const std::string stem = c.name + (rk[yi].y == "strength_Pa" ? "" : "-first-failure");
    c.figure(stem,
             {{"title", fmt::format("Fig. 2 ({}): {} of {} materials, {} runs; colour = b", c.name, what, n_mat,
                                    rk[yi].r.n_points)},
              {"panels", panels}, {"ncols", 3}, {"panel_size", {5.0, 3.9}}},
             fmt::format("Fig. 2, {}: normalised by eq. 11 (top) and by each material's own plateaus (bottom), against "
                         "A_fluid alone (left), the seed reading (middle) and the best other form (right)",
                         what));
  }

  // the materials
  c.md << "### The materials\n\n| # | E (GPa) | ν | a | K_fl (GPa) | φ0 | σc (MPa) | b | eq. 11 σmin (MPa) | "
          "measured at the smallest / largest A (MPa) | gain g |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  const auto E = c.table.column("solid.young_modulus"), K = c.table.column("solid.bulk_modulus"),
             Ks = c.table.column("solid.grain_bulk_modulus"), Kfl = c.table.column("fluid.bulk_modulus"),
             phi = c.table.column("solid.porosity"), sc = c.table.column("solid.compressive_strength"),
             bb = c.table.column("solid.pore_pressure_factor"), e11 = c.table.column("sigma_min_eq11_Pa"),
             A = c.table.column("a_fluid_Pa"), S = c.table.column("strength_Pa"), point = c.table.column("point");
  const auto derived = derived_by_point(c);
  for (int m = 0; m < static_cast<int>(n_mat); ++m) {
    std::size_t lo = c.table.rows.size(), hi = lo;
    for (std::size_t i = 0; i < c.table.rows.size(); ++i) {
      if (mat[i] != m) continue;
      if (lo == c.table.rows.size() || A[i] < A[lo]) lo = i;
      if (hi == c.table.rows.size() || A[i] > A[hi]) hi = i;
    }
    const std::size_t i = lo;
    // nu, a and the "stress" rule's feedback gain g = K_fl a^2 beta/(phi0 K) as the engine derives them
    const nlohmann::json& d = derived.at(static_cast<long long>(point[i]));
    const double nu = d.at("solid_poisson_ratio").get<double>(), a = d.at("solid_biot_a").get<double>();
    const double gain = d.at("fluid_feedback_gain").get<double>();
    c.md << fmt::format("| {} | {:.1f} | {:.3f} | {:.3f} | {:.2f} | {:.3f} | {:.1f} | {:.3f} | {:.2f} | {:.2f} / {:.2f} | {} |\n",
                        m, E[i] / 1e9, nu, a, Kfl[i] / 1e9, phi[i], sc[i] / 1e6, bb[i], e11[i] / 1e6,
                        S[lo] / 1e6, S[hi] / 1e6, fmt::format("{:.2f}", gain));
  }
  c.md << "\n";
}

}  // namespace

std::vector<ReportSection> uniaxial_report_sections() {
  return {
      {"uniaxial", "fig1", fig1_applies, fig1_write},
      {"uniaxial", "post_failure", post_failure_applies, post_failure_write},
      {"uniaxial", "fig2", collapse_applies, collapse_write},
  };
}

}  // namespace hca::cli
