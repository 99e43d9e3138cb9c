// The shear sections of `hca report` (app/report_shear.hpp): the shared rows, curves, eq. 15 fits
// and figure helpers, and Fig. 4 (tau_c against sigma_N with k = 0, the brittle and the plastic
// branch, eq. 14 in both readings). Fig. 5a/5b/6 are in app/report_shear_fig5.cpp, Fig. 7 in
// app/report_shear_fig7.cpp.
#include "app/report_shear.hpp"
#include "engine/protocol.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "fit/drawn_line.hpp"
#include "fit/error.hpp"
#include "fit/plot.hpp"
#include "fit/report.hpp"
#include "sweep/query.hpp"

namespace fs = std::filesystem;

namespace hca::cli::shear {

bool same(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(std::abs(a), std::abs(b)); }

bool is_shear_study(const ReportContext& c) {
  return c.table.has("normal_stress_start_shear_Pa") && c.table.has("strength_Pa") && !c.table.rows.empty();
}

namespace {
// A key of a stored run's resolved scene, which records every key the run read (engine/scene_reader.hpp):
// its absence is a store this hca did not write, not a default to fill in.
const nlohmann::json& key_of(const nlohmann::json& s, const char* key, const std::string& run_id) {
  const auto it = s.find(key);
  if (it == s.end()) throw std::runtime_error(fmt::format("report: run {}'s stored scene has no {}", run_id, key));
  return *it;
}
double num(const nlohmann::json& s, const char* key, const std::string& run_id) {
  return key_of(s, key, run_id).get<double>();
}
std::string str(const nlohmann::json& s, const char* key, const std::string& run_id) {
  return key_of(s, key, run_id).get<std::string>();
}
}  // namespace

std::vector<Row> rows_of(const ReportContext& c) {
  std::map<long long, std::pair<std::string, nlohmann::json>> scene;  // point -> (run id, resolved scene)
  {
    sweep::Store store(c.db, sweep::Store::Mode::read);
    for (sweep::StoredRun& r : sweep::study_runs(store, sweep::RunSelection::ok))
      scene[r.point] = {r.run_id, std::move(r.scene)};
  }
  const auto point = c.table.column("point"), tau = c.table.column("strength_Pa"),
             first = c.table.column("first_failure_stress_Pa"), eps = c.table.column("strain_at_peak");
  const auto a = c.table.has("a_fluid_shear_Pa") ? c.table.column("a_fluid_shear_Pa")
                                                 : std::vector<double>(point.size(), NAN);
  std::vector<Row> out;
  for (std::size_t i = 0; i < point.size(); ++i) {
    const auto it = scene.find(static_cast<long long>(point[i]));
    if (it == scene.end()) continue;
    // a run whose strength is beyond the model's validity is left out (report_command.cpp counts it)
    if (c.table.left_out_as_invalid(i, {"strength_Pa"})) continue;
    const nlohmann::json& s = it->second.second;
    Row r;
    r.table_row = i;
    r.point = it->first;
    r.run_id = it->second.first;
    const std::string& id = r.run_id;
    r.sigma_n_Pa = num(s, "loading.normal_stress", id);
    r.rate_1_s = num(s, "loading.strain_rate", id);
    r.a_prime_Pa = a[i] > 0 && std::isfinite(a[i]) ? a[i] : NAN;
    r.undrained = !std::isfinite(r.a_prime_Pa);
    // the layer's layout as the engine lays it (hca::derived_values: the protocol's own function)
    const nlohmann::json layout = derived_values(s);
    r.height_m = num(s, "sample.height", id);
    r.spacings = layout.at("rows").get<int>() - 1;
    r.layer_rows = layout.at("interface_rows").get<int>();
    r.width_fraction = layout.at("interface_width_fraction").get<double>();
    r.boundary = s.contains("fluid.boundary_top") ? str(s, "fluid.boundary_top", id) : std::string("impermeable");
    r.hardening_Pa = num(s, "interface.hardening_modulus", id);
    r.yield_Pa = num(s, "interface.yield_stress", id);
    r.b = num(s, "interface.pore_pressure_factor", id);
    r.rule = s.contains("fluid.pore_volume_rule") ? str(s, "fluid.pore_volume_rule", id) : std::string("biot");
    r.tau_Pa = tau[i];
    r.first_Pa = first[i];
    r.strain_at_peak = eps[i];
    out.push_back(r);
  }
  return out;
}

bool one_interface(const std::vector<Row>& rows) {
  return levels(rows, &Row::hardening_Pa).size() <= 1 && levels(rows, &Row::yield_Pa).size() <= 1;
}

std::vector<double> levels(const std::vector<Row>& rows, double Row::*member) {
  std::vector<double> v;
  for (const Row& r : rows)
    if (std::isfinite(r.*member)) v.push_back(r.*member);
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end(), same), v.end());
  return v;
}

std::string Curve::label() const {
  return fmt::format("σN = {:g} MPa, L0/L = {:.3g}, {}, {:g} 1/s", sigma_n_Pa / 1e6, width_fraction, boundary,
                     rate_1_s);
}

std::vector<Curve> curves_of(const std::vector<Row>& rows) {
  std::vector<Curve> out;
  auto match = [](const Curve& k, const Row& r) {
    return same(k.sigma_n_Pa, r.sigma_n_Pa) && same(k.rate_1_s, r.rate_1_s) && same(k.width_fraction, r.width_fraction) &&
           k.boundary == r.boundary;
  };
  for (const Row& r : rows) {
    auto it = std::find_if(out.begin(), out.end(), [&](const Curve& k) { return match(k, r); });
    if (it == out.end()) {
      out.push_back({r.sigma_n_Pa, r.rate_1_s, r.width_fraction, r.boundary, {}, nullptr});
      it = out.end() - 1;
    }
    if (r.undrained) it->undrained = &r;
    else it->points.push_back(&r);
  }
  for (Curve& k : out)
    std::sort(k.points.begin(), k.points.end(), [](const Row* a, const Row* b) { return a->a_prime_Pa < b->a_prime_Pa; });
  std::sort(out.begin(), out.end(), [](const Curve& a, const Curve& b) {
    return std::tie(a.boundary, a.rate_1_s, a.sigma_n_Pa, a.width_fraction) >
           std::tie(b.boundary, b.rate_1_s, b.sigma_n_Pa, b.width_fraction);
  });
  std::reverse(out.begin(), out.end());
  return out;
}

// ------------------------------------------------------------------------------------------------
// eq. 15 (fit/eq15.hpp)
// ------------------------------------------------------------------------------------------------

Eq15 fit_eq15(const Curve& curve, int bootstrap) {
  fit::Table t;
  t.columns = {"a_fluid_shear_Pa", "strength_Pa"};
  for (const Row* r : curve.points) t.rows.push_back({r->a_prime_Pa, r->tau_Pa});
  t.source = curve.label();
  return fit::fit_eq15(t, bootstrap, curve.undrained ? curve.undrained->tau_Pa : NAN);
}

const fit::FitResult& eq15_used(const Eq15& f) { return f.has_reduced && f.used != "eq. 15" ? f.reduced : f.full; }

std::vector<double> eq15_curve(const Eq15& f, const std::vector<double>& a) { return fit::evaluate(eq15_used(f), a); }

FitLine fit_line(const Eq15& f, const Curve& curve, int n) {
  FitLine l;
  std::vector<double> px, py;
  for (const Row* r : curve.points) {
    px.push_back(r->a_prime_Pa);
    py.push_back(r->tau_Pa);
  }
  l.a_Pa = fit::log_grid(px.front(), px.back(), n);
  l.tau_Pa = eq15_curve(f, l.a_Pa);
  const auto at_points = fit::evaluate(eq15_used(f), px);
  l.scale_Pa = fit::max_abs_residual(py, at_points);
  const auto e = fit::line_excursion(px, py, l.a_Pa, l.tau_Pa);
  l.excursion_Pa = e.excursion;
  l.at_a_Pa = e.at_x;
  l.used = f.used;
  l.drawn = l.excursion_Pa <= l.scale_Pa;
  // the six-parameter fit's line, for comparison (the figures drew it before the rule chose)
  const auto full_line = fit::evaluate(f.full, l.a_Pa), full_points = fit::evaluate(f.full, px);
  l.record = {{"curve", curve.label()},
              {"used", f.used},
              {"drawn", l.drawn},
              {"why_not_drawn", l.drawn ? "" : "it leaves the band of its neighbouring points by more than its residual scale"},
              {"excursion_Pa", l.excursion_Pa},
              {"residual_scale_Pa", l.scale_Pa},
              {"at_a_prime_Pa", l.at_a_Pa},
              {"points", {{"a_prime_Pa", px}, {"tau_Pa", py}, {"fit_tau_Pa", at_points}}},
              {"line", {{"a_prime_Pa", l.a_Pa}, {"tau_Pa", l.tau_Pa}}},
              {"six_parameter", {{"excursion_Pa", fit::line_excursion(px, py, l.a_Pa, full_line).excursion},
                                 {"residual_scale_Pa", fit::max_abs_residual(py, full_points)},
                                 {"fit_tau_Pa", full_points},
                                 {"line_tau_Pa", full_line}}}};
  return l;
}

std::string fit_line_note(const FitLine& l) {
  return l.drawn ? std::string()
                 : fmt::format("The eq. 15 line ({}) of {} is not drawn: between neighbouring points it leaves their band by "
                               "{:.3g} MPa at A' = {:.3g} MPa, more than its residual scale {:.3g} MPa, so it would show a "
                               "feature no point has.",
                               l.used, l.record["curve"].get<std::string>(), l.excursion_Pa / 1e6, l.at_a_Pa / 1e6,
                               l.scale_Pa / 1e6);
}

namespace {
// One parameter's row: value ± SE, the 95 % bootstrap interval and (optionally) whether identified.
std::string param_row(const fit::ParamResult& p, const char* identified) {
  const bool lvl = p.unit == "Pa";
  const double sc = lvl ? 1e6 : 1.0;
  const std::string unit = lvl ? " MPa" : (p.unit == "1" ? "" : " " + p.unit);
  const std::string boot = p.bootstrap && std::isfinite(p.bootstrap->lo)
                               ? fmt::format("[{:.4g}, {:.4g}]{}", p.bootstrap->lo / sc, p.bootstrap->hi / sc, unit)
                               : "–";
  return fmt::format("| {} | {}{}{} | {} |{}\n", p.name, pm(p.value, p.std_error, sc, 4), unit,
                     p.at_bound ? " (at a bound)" : "", boot, identified ? fmt::format(" {} |", identified) : "");
}
}  // namespace

std::string eq15_table(const Eq15& f) {
  std::string s = "| parameter | value ± SE | 95 % bootstrap | identified |\n|---|---|---|---|\n";
  for (const auto& p : f.full.params) {
    const bool id = std::find(f.identified.begin(), f.identified.end(), p.name) != f.identified.end();
    s += param_row(p, id ? "yes" : "no");
  }
  if (!f.has_reduced) return s;
  s += f.anchored ? fmt::format("\nThe data do not carry the exp term; with τ2 = 0 and τ0 + τ1 held at the k = 0 run's τc, "
                                "eq. 15 is eq. 13 with σmin = τ0 + τ1, σmax = τ0 and x0 = 1/c1 (R² = {:.4f}):\n\n",
                                f.reduced.quality.r2)
                  : fmt::format("\nThe data do not carry the exp term; with τ2 = 0 (R² = {:.4f}):\n\n", f.reduced.quality.r2);
  s += "| parameter | value ± SE | 95 % bootstrap |\n|---|---|---|\n";
  for (const auto& p : f.reduced.params)
    if (!p.fixed) s += param_row(p, nullptr);
  return s;
}


const std::vector<ContinuumPoint>& continuum_fig4() {
  static const std::vector<ContinuumPoint> v = {{2e6, 20.8e6},  {5e6, 21.6e6},    {10e6, 22.9e6}, {20e6, 28.1e6},
                                                {41.7e6, 47.7e6}, {62.5e6, 66.7e6}, {80e6, 82.7e6}};
  return v;
}
const std::vector<ContinuumPoint>& continuum_fig5() {
  static const std::vector<ContinuumPoint> v = {{5e6, 37.0e6}, {2e7, 37.2e6}, {2e8, 37.6e6},
                                                {1e9, 38.7e6}, {1e10, 41.0e6}, {2e11, 44.9e6}};
  return v;
}

}  // namespace hca::cli::shear

namespace hca::cli {

using shear::Row;

namespace shear {

static nlohmann::json xy(const std::vector<double>& x, const std::vector<double>& y, double sx, double sy) {
  nlohmann::json a = nlohmann::json::array(), b = nlohmann::json::array();
  for (std::size_t i = 0; i < x.size(); ++i) {
    a.push_back(x[i] / sx);
    b.push_back(y[i] / sy);
  }
  return {{"x", a}, {"y", b}};
}

nlohmann::json series(const std::vector<double>& x, const std::vector<double>& y, double sx, double sy,
                      const std::string& label, const std::string& style, const std::string& color) {
  nlohmann::json s = xy(x, y, sx, sy);
  s["label"] = label.empty() ? nlohmann::json(nullptr) : nlohmann::json(label);
  s["style"] = style;
  if (!color.empty()) s["color"] = color;
  return s;
}

const char* const kColors[10] = {"tab:blue",   "tab:orange", "tab:green", "tab:red",   "tab:purple",
                                 "tab:brown", "tab:pink",   "tab:gray",  "tab:olive", "tab:cyan"};

}  // namespace shear

using shear::kColors;
using shear::series;

namespace {

fit::Table subtable(const fit::Table& t, const std::vector<std::size_t>& rows) {
  fit::Table s;
  s.columns = t.columns;
  s.source = t.source;
  for (std::size_t i : rows) s.rows.push_back(t.rows[i]);
  return s;
}

// Whether the runs share the layer's hardening, b and the pore-volume rule.
bool same_layer_settings(const std::vector<Row>& rows) {
  for (const Row& r : rows)
    if (r.hardening_Pa != rows.front().hardening_Pa || r.b != rows.front().b || r.rule != rows.front().rule) return false;
  return true;
}

// ------------------------------------------------------------------------------------------------
// Fig. 4: tau_c against sigma_N, k = 0
// ------------------------------------------------------------------------------------------------

bool fig4_applies(const ReportContext& c) {
  if (!shear::is_shear_study(c)) return false;
  const auto rows = shear::rows_of(c);
  for (const Row& r : rows)
    if (!r.undrained) return false;
  return shear::one_interface(rows) && shear::levels(rows, &Row::sigma_n_Pa).size() >= 4;
}

void fig4_write(ReportContext& c) {
  auto rows = shear::rows_of(c);
  std::sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.sigma_n_Pa < b.sigma_n_Pa; });
  const std::size_t n = rows.size();
  const Row& r0 = rows.front();
  c.md << fmt::format(
      "## Fig. 4: shear strength against the normal stress, impermeable (k = 0)\n\n"
      "{} runs, σN from {:g} to {:g} MPa at {:g} 1/s; L = {:g} mm at {} row spacings, a {}-row layer (L0/L = {:.4f}), "
      "h = {:g} GPa, b = {:g}, `{}` pore-volume rule.{}\n\n",
      n, r0.sigma_n_Pa / 1e6, rows.back().sigma_n_Pa / 1e6, r0.rate_1_s, 1e3 * r0.height_m, r0.spacings, r0.layer_rows,
      r0.width_fraction, r0.hardening_Pa / 1e9, r0.b, r0.rule,
      same_layer_settings(rows) ? "" : " (the runs differ in h, b or the rule: read the table with care)");

  // the two branches: a hinge (two straight segments, the split with the least squared residual)
  struct Line {
    double slope = 0, icpt = 0, sse = 0;
  };
  auto line = [&](std::size_t a, std::size_t b) {  // points [a, b)
    double sx = 0, sy = 0, sxx = 0, sxy = 0, m = double(b - a);
    for (std::size_t i = a; i < b; ++i) {
      sx += rows[i].sigma_n_Pa;
      sy += rows[i].tau_Pa;
      sxx += rows[i].sigma_n_Pa * rows[i].sigma_n_Pa;
      sxy += rows[i].sigma_n_Pa * rows[i].tau_Pa;
    }
    Line l;
    l.slope = (m * sxy - sx * sy) / (m * sxx - sx * sx);
    l.icpt = (sy - l.slope * sx) / m;
    for (std::size_t i = a; i < b; ++i) l.sse += std::pow(rows[i].tau_Pa - l.icpt - l.slope * rows[i].sigma_n_Pa, 2);
    return l;
  };
  std::size_t split = 0;
  Line lo, hi;
  double best = INFINITY;
  for (std::size_t s = 2; s + 2 <= n; ++s) {
    const Line a = line(0, s), b = line(s, n);
    if (a.sse + b.sse < best) {
      best = a.sse + b.sse;
      split = s;
      lo = a;
      hi = b;
    }
  }
  bool rising = split > 0;
  for (std::size_t i = split + 1; i < n && split > 0; ++i) rising = rising && rows[i].tau_Pa > rows[i - 1].tau_Pa;
  const bool two = split > 0 && lo.slope > 0 && hi.slope > 2 * lo.slope;
  c.summary["fig4"]["hinge"] = {{"split_index", split},
                                {"brittle_max_sigma_n_Pa", split ? rows[split - 1].sigma_n_Pa : NAN},
                                {"plastic_min_sigma_n_Pa", split ? rows[split].sigma_n_Pa : NAN},
                                {"slope_brittle", lo.slope},
                                {"slope_plastic", hi.slope},
                                {"two_branches", two},
                                {"plastic_rising", rising}};

  // table; the continuum limit (model.md 11c items 16-17) was computed for the former layer only
  const bool continuum = shear::same(r0.hardening_Pa, 2e9) && shear::same(r0.yield_Pa, 21.7e6);
  c.md << (continuum ? "| σN (MPa) | τc (MPa) | first failure (MPa) | shear strain at peak | continuum (model.md 11c) | branch |\n"
                       "|---|---|---|---|---|---|\n"
                     : "| σN (MPa) | τc (MPa) | first failure (MPa) | shear strain at peak | segment of the hinge fit |\n"
                       "|---|---|---|---|---|\n");
  for (std::size_t i = 0; i < n; ++i) {
    std::string cont = "–";
    for (const auto& p : shear::continuum_fig4())
      if (shear::same(p.x, rows[i].sigma_n_Pa)) cont = fmt::format("{:.1f} ({})", p.tau_Pa / 1e6, pct(rows[i].tau_Pa / p.tau_Pa - 1, 1));
    const std::string branch = two ? (i < split ? "brittle" : "plastic") : (i < split ? "lower" : "upper");
    c.md << (continuum ? fmt::format("| {:g} | {:.2f} | {:.2f} | {:.3f} % | {} | {} |\n", rows[i].sigma_n_Pa / 1e6,
                                     rows[i].tau_Pa / 1e6, rows[i].first_Pa / 1e6, 100 * rows[i].strain_at_peak, cont, branch)
                       : fmt::format("| {:g} | {:.2f} | {:.2f} | {:.3f} % | {} |\n", rows[i].sigma_n_Pa / 1e6,
                                     rows[i].tau_Pa / 1e6, rows[i].first_Pa / 1e6, 100 * rows[i].strain_at_peak, branch));
  }
  if (continuum)
    c.md << "\nThe continuum column is the limit of ../shared/spec/model.md sec. 11c items 16–17 (h = 2 GPa, in "
            "brackets our difference from it); it applies only to runs at h = 2 GPa, b = 1, biot rule.\n";
  c.md << "\n";
  if (two)
    c.md << fmt::format(
        "**Two branches.** A hinge fit (two straight segments, the split with the least squared residual) puts the "
        "break between σN = {:g} and {:g} MPa: dτc/dσN = {:.3f} on the brittle branch (failure before yield, the "
        "Drucker–Prager value of the elastic state) and {:.3f} on the plastic branch (yield, then dilatancy "
        "strengthening), {:.1f} times steeper; τc {} along the plastic branch.{}\n\n",
        split ? rows[split - 1].sigma_n_Pa / 1e6 : NAN, split ? rows[split].sigma_n_Pa / 1e6 : NAN, lo.slope, hi.slope,
        hi.slope / lo.slope, rising ? "rises at every step" : "does not rise at every step",
        continuum ? " The continuum limit puts the change between 10 and 20 MPa." : "");
  else
    c.md << fmt::format(
        "**Not the paper's two branches.** A hinge fit (two straight segments, the split with the least squared "
        "residual) puts its break between σN = {:g} and {:g} MPa, with dτc/dσN = {:.3f} below and {:.3f} above ({:.2f} "
        "times): the upper segment is not steeper than the lower, as a plastic branch after a brittle one would be. "
        "Eq. 14 is fitted below to the upper segment, where the report looks for the plastic branch; that the "
        "upper segment is one is the hinge's split, not a mechanism the runs show.\n\n",
        split ? rows[split - 1].sigma_n_Pa / 1e6 : NAN, split ? rows[split].sigma_n_Pa / 1e6 : NAN, lo.slope, hi.slope,
        hi.slope / lo.slope);

  // eq. 14 on the plastic branch, both readings
  std::vector<std::size_t> plastic;
  for (std::size_t i = split; i < n; ++i) plastic.push_back(rows[i].table_row);
  struct F {
    const char* law;
    const char* formula;
    fit::FitResult r;
    bool ok = false;
    std::string why;
  };
  std::vector<F> fits = {{"dilatancy", "τ0 (1 + σN/σN0)^q", {}, false, ""},
                         {"dilatancy_sum", "τ0 [1 + (σN/σN0)^q]", {}, false, ""}};
  const fit::Table pt = subtable(c.table, plastic);
  for (auto& f : fits) {
    fit::FitOptions o;
    o.bootstrap = 200;
    o.x_column = "loading.normal_stress";
    try {
      f.r = fit::fit_law(f.law, pt, o);
      f.ok = true;
      c.summary["fig4"]["fits"][f.law] = fit::to_json(f.r);
    } catch (const fit::FitError& e) {
      f.why = e.what();
    }
  }
  c.md << fmt::format("### Eq. 14 on the {} ({} points, σN ≥ {:g} MPa)\n\n"
                      "| reading | τ0 (MPa) | σN0 (MPa) | q | 95 % bootstrap of q | R² | AIC |\n|---|---|---|---|---|---|---|\n",
                      two ? "plastic branch" : "upper segment", plastic.size(), split < n ? rows[split].sigma_n_Pa / 1e6 : NAN);
  for (const auto& f : fits) {
    if (!f.ok) {
      c.md << fmt::format("| {} | not fitted: {} | | | | | |\n", f.formula, f.why);
      continue;
    }
    const auto& q = f.r.param("q");
    c.md << fmt::format("| {} | {} | {} | {} | {} | {:.5f} | {:.1f} |\n", f.formula,
                        pm(f.r.param("tau0").value, f.r.param("tau0").std_error, 1e6),
                        pm(f.r.param("sigma_n0").value, f.r.param("sigma_n0").std_error, 1e6), pm(q.value, q.std_error),
                        q.bootstrap ? fmt::format("[{:.3f}, {:.3f}]", q.bootstrap->lo, q.bootstrap->hi) : "–",
                        f.r.quality.r2, f.r.quality.aic);
  }
  c.md << "\n**Against the paper.**\n\n| feature | paper | ours |\n|---|---|---|\n";
  c.md << fmt::format("| a brittle and a plastic branch | yes | {}: break between σN = {:g} and {:g} MPa, slopes {:.3f} and {:.3f} |\n",
                      two && rising ? "yes" : "no", split ? rows[split - 1].sigma_n_Pa / 1e6 : NAN,
                      split ? rows[split].sigma_n_Pa / 1e6 : NAN, lo.slope, hi.slope);
  for (const auto& f : fits)
    if (f.ok) {
      const auto& q = f.r.param("q");
      c.md << fmt::format("| q of eq. 14, {} | ≈ 0.55 | {}: {:+.2f} from the paper ({:.0f} standard errors) |\n", f.formula,
                          pm(q.value, q.std_error), q.value - 0.55, std::abs(q.value - 0.55) / q.std_error);
    }
  c.md << "\nThe paper's q ≈ 0.55; the difference from it, in our runs, is the shape of the plastic branch that the "
          "hardening modulus h sets (docs/model.md, \"Sensitivity to h\"): no source gives h, and we did not tune it.\n\n";

  // figure
  std::vector<double> sn, tau, ff;
  for (const Row& r : rows) {
    sn.push_back(r.sigma_n_Pa);
    tau.push_back(r.tau_Pa);
    ff.push_back(r.first_Pa);
  }
  nlohmann::json ss = nlohmann::json::array();
  ss.push_back(series(sn, tau, 1e6, 1e6, "τc (peak)", "o", "tab:blue"));
  ss.push_back(series(sn, ff, 1e6, 1e6, "first pair failure", "x", "0.4"));
  {
    std::vector<double> x, y;
    for (const auto& p : shear::continuum_fig4()) {
      x.push_back(p.x);
      y.push_back(p.tau_Pa);
    }
    if (continuum) ss.push_back(series(x, y, 1e6, 1e6, "continuum limit (model.md 11c)", "s", "tab:green"));
  }
  if (split) {
    std::vector<double> x = {rows.front().sigma_n_Pa, rows[split].sigma_n_Pa}, y;
    for (double v : x) y.push_back(lo.icpt + lo.slope * v);
    ss.push_back(series(x, y, 1e6, 1e6, fmt::format("{}, slope {:.2f}", two ? "brittle branch" : "lower segment of the hinge fit",
                                                      lo.slope), ":", "0.5"));
  }
  const char* fcol[] = {"tab:red", "tab:purple"};
  for (std::size_t k = 0; k < fits.size(); ++k)
    if (fits[k].ok) {
      std::vector<double> g;
      for (int i = 0; i <= 60; ++i) g.push_back(rows[split].sigma_n_Pa + (rows.back().sigma_n_Pa - rows[split].sigma_n_Pa) * i / 60.0);
      ss.push_back(series(g, fit::evaluate(fits[k].r, g), 1e6, 1e6,
                          fmt::format("eq. 14 {}: q = {:.2f}", fits[k].formula, fits[k].r.param("q").value),
                          k ? "--" : "-", fcol[k]));
    }
  nlohmann::json spec = {{"title", fmt::format("Fig. 4 ({}): τc against σN, k = 0, {} row spacings, {:g} 1/s", c.name,
                                               r0.spacings, r0.rate_1_s)},
                         {"panel_size", {6.4, 4.4}},
                         {"panels", {{{"x_label", "normal stress σN [MPa]"},
                                      {"y_label", "shear strength τc [MPa]"},
                                      {"legend_loc", "upper left"},
                                      {"series", ss}}}}};
  c.figure(c.name + "-fig4", spec,
           "Fig. 4: τc against σN with k = 0; the brittle branch (dotted), eq. 14 on the plastic branch in both readings");
}

}  // namespace

std::vector<ReportSection> shear_fig4_report_sections() { return {{"shear", "fig4", fig4_applies, fig4_write}}; }

}  // namespace hca::cli
