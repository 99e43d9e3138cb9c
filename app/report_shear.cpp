// The shear sections of `hca report` (app/report_shear.hpp): Fig. 4 (tau_c against sigma_N with
// k = 0, the brittle and the plastic branch, eq. 14 in both readings), Fig. 5a (tau_c against A'
// at two rates, eq. 15, the interior minimum or its absence beside the continuum limit), Fig. 5b
// and Fig. 6 (pore-pressure and mean-stress profiles across the layer). The shared rows, curves and
// eq. 15 fits are here too; Fig. 7 is in app/report_shear_fig7.cpp.
#include "app/report_shear.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "fit/error.hpp"
#include "fit/plot.hpp"
#include "fit/report.hpp"
#include "sweep/store.hpp"

namespace fs = std::filesystem;

namespace hca::cli::shear {

bool same(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(std::abs(a), std::abs(b)); }

bool is_shear_study(const ReportContext& c) {
  return c.table.has("normal_stress_start_shear_Pa") && c.table.has("strength_Pa") && !c.table.rows.empty();
}

namespace {
double num(const nlohmann::json& s, const char* key, double fallback) {
  const auto it = s.find(key);
  return it == s.end() || !it->is_number() ? fallback : it->get<double>();
}
std::string str(const nlohmann::json& s, const char* key, const char* fallback) {
  const auto it = s.find(key);
  return it == s.end() || !it->is_string() ? fallback : it->get<std::string>();
}
}  // namespace

std::vector<Row> rows_of(const ReportContext& c) {
  std::map<long long, std::pair<std::string, nlohmann::json>> scene;  // point -> (run id, resolved scene)
  {
    sweep::Store store(c.db, sweep::Store::Mode::read);
    sweep::Stmt s(store.db(), "SELECT r.point, r.run_id, runs.scene FROM results r JOIN runs ON runs.run_id = "
                              "r.run_id WHERE r.status = 'ok'");
    while (s.step()) scene[s.integer(0)] = {s.text(1), nlohmann::json::parse(s.text(2))};
  }
  const auto point = c.table.column("point"), tau = c.table.column("strength_Pa"),
             first = c.table.column("first_failure_stress_Pa"), eps = c.table.column("strain_at_peak");
  const auto a = c.table.has("a_fluid_shear_Pa") ? c.table.column("a_fluid_shear_Pa")
                                                 : std::vector<double>(point.size(), NAN);
  const auto lp = c.table.has("layer_pore_pressure_Pa") ? c.table.column("layer_pore_pressure_Pa")
                                                        : std::vector<double>(point.size(), NAN);
  std::vector<Row> out;
  for (std::size_t i = 0; i < point.size(); ++i) {
    const auto it = scene.find(static_cast<long long>(point[i]));
    if (it == scene.end()) continue;
    const nlohmann::json& s = it->second.second;
    Row r;
    r.table_row = i;
    r.point = it->first;
    r.run_id = it->second.first;
    r.sigma_n_Pa = num(s, "loading.normal_stress", 41.7e6);
    r.rate_1_s = num(s, "loading.strain_rate", NAN);
    r.a_prime_Pa = a[i] > 0 && std::isfinite(a[i]) ? a[i] : NAN;
    r.undrained = !std::isfinite(r.a_prime_Pa);
    // the layout of engine/protocols/shear.cpp: row spacing d sqrt(3)/2, round(L0 / spacing) rows
    const double L = num(s, "sample.height", 0.01), d = num(s, "sample.element_size", L / (96 * std::sqrt(3.0) / 2));
    const double spacing = d * std::sqrt(3.0) / 2, L0 = num(s, "sample.interface_width", 0.052 * L);
    r.height_m = L;
    r.spacings = static_cast<int>(std::lround(L / spacing));
    r.layer_rows = std::max(1, static_cast<int>(std::lround(L0 / spacing)));
    r.width_fraction = double(r.layer_rows) / double(r.spacings);
    r.boundary = str(s, "fluid.boundary_top", "impermeable");
    r.hardening_Pa = num(s, "interface.hardening_modulus", 2e9);
    r.b = num(s, "interface.pore_pressure_factor", 1.0);
    r.rule = str(s, "fluid.pore_volume_rule", "biot");
    r.tau_Pa = tau[i];
    r.first_Pa = first[i];
    r.strain_at_peak = eps[i];
    r.layer_pressure_Pa = lp[i];
    out.push_back(r);
  }
  return out;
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

std::vector<double> eq15_curve(const Eq15& f, const std::vector<double>& a) { return fit::evaluate(f.full, a); }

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

namespace {

fit::Table subtable(const fit::Table& t, const std::vector<std::size_t>& rows) {
  fit::Table s;
  s.columns = t.columns;
  s.source = t.source;
  for (std::size_t i : rows) s.rows.push_back(t.rows[i]);
  return s;
}

nlohmann::json xy(const std::vector<double>& x, const std::vector<double>& y, double sx, double sy) {
  nlohmann::json a = nlohmann::json::array(), b = nlohmann::json::array();
  for (std::size_t i = 0; i < x.size(); ++i) {
    a.push_back(x[i] / sx);
    b.push_back(y[i] / sy);
  }
  return {{"x", a}, {"y", b}};
}

nlohmann::json series(const std::vector<double>& x, const std::vector<double>& y, double sx, double sy,
                      const std::string& label, const std::string& style, const std::string& color = "") {
  nlohmann::json s = xy(x, y, sx, sy);
  s["label"] = label.empty() ? nlohmann::json(nullptr) : nlohmann::json(label);
  s["style"] = style;
  if (!color.empty()) s["color"] = color;
  return s;
}

const char* kColors[] = {"tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown", "tab:pink",
                         "tab:gray", "tab:olive", "tab:cyan"};

bool single_rate_scene_settings(const std::vector<Row>& rows) {
  for (const Row& r : rows)
    if (r.hardening_Pa != rows.front().hardening_Pa || r.b != rows.front().b || r.rule != rows.front().rule) return false;
  return true;
}

}  // namespace

// ------------------------------------------------------------------------------------------------
// Fig. 4: tau_c against sigma_N, k = 0
// ------------------------------------------------------------------------------------------------

bool fig4_applies(const ReportContext& c) {
  if (!shear::is_shear_study(c)) return false;
  const auto rows = shear::rows_of(c);
  for (const Row& r : rows)
    if (!r.undrained) return false;
  return shear::levels(rows, &Row::sigma_n_Pa).size() >= 4;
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
      single_rate_scene_settings(rows) ? "" : " (the runs differ in h, b or the rule: read the table with care)");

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

  // table
  c.md << "| σN (MPa) | τc (MPa) | first failure (MPa) | shear strain at peak | continuum (model.md 11c) | branch |\n"
          "|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < n; ++i) {
    std::string cont = "–";
    for (const auto& p : shear::continuum_fig4())
      if (shear::same(p.x, rows[i].sigma_n_Pa)) cont = fmt::format("{:.1f} ({})", p.tau_Pa / 1e6, pct(rows[i].tau_Pa / p.tau_Pa - 1, 1));
    c.md << fmt::format("| {:g} | {:.2f} | {:.2f} | {:.3f} % | {} | {} |\n", rows[i].sigma_n_Pa / 1e6, rows[i].tau_Pa / 1e6,
                        rows[i].first_Pa / 1e6, 100 * rows[i].strain_at_peak, cont, i < split ? "brittle" : "plastic");
  }
  c.md << fmt::format(
      "\nThe continuum column is the limit of ../shared/spec/model.md sec. 11c items 16–17 (h = 2 GPa, in "
      "brackets our difference from it); it applies only to runs at h = 2 GPa, b = 1, biot rule.\n\n"
      "**Two branches.** A hinge fit (two straight segments, the split with the least squared residual) puts the "
      "break between σN = {:g} and {:g} MPa: dτc/dσN = {:.3f} on the brittle branch (failure before yield, the "
      "Drucker–Prager value of the elastic state) and {:.3f} on the plastic branch (yield, then dilatancy "
      "strengthening), {:.1f} times steeper; τc {} along the plastic branch. The continuum limit puts the change "
      "between 10 and 20 MPa.\n\n",
      split ? rows[split - 1].sigma_n_Pa / 1e6 : NAN, split ? rows[split].sigma_n_Pa / 1e6 : NAN, lo.slope, hi.slope,
      hi.slope / lo.slope, rising ? "rises at every step" : "does not rise at every step");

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
  c.md << fmt::format("### Eq. 14 on the plastic branch ({} points, σN ≥ {:g} MPa)\n\n"
                      "| reading | τ0 (MPa) | σN0 (MPa) | q | 95 % bootstrap of q | R² | AIC |\n|---|---|---|---|---|---|---|\n",
                      plastic.size(), split < n ? rows[split].sigma_n_Pa / 1e6 : NAN);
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
    if (shear::same(r0.hardening_Pa, 2e9)) ss.push_back(series(x, y, 1e6, 1e6, "continuum limit (model.md 11c)", "s", "tab:green"));
  }
  if (split) {
    std::vector<double> x = {rows.front().sigma_n_Pa, rows[split].sigma_n_Pa}, y;
    for (double v : x) y.push_back(lo.icpt + lo.slope * v);
    ss.push_back(series(x, y, 1e6, 1e6, fmt::format("brittle branch, slope {:.2f}", lo.slope), ":", "0.5"));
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

// ------------------------------------------------------------------------------------------------
// Fig. 5a: tau_c against A'; Fig. 5b and Fig. 6: profiles across the layer
// ------------------------------------------------------------------------------------------------

bool fig5_applies(const ReportContext& c) {
  if (!shear::is_shear_study(c)) return false;
  const auto rows = shear::rows_of(c);
  std::vector<Row> wet;
  for (const Row& r : rows)
    if (!r.undrained) wet.push_back(r);
  return shear::levels(wet, &Row::a_prime_Pa).size() >= 4 && shear::levels(rows, &Row::sigma_n_Pa).size() == 1 &&
         shear::levels(rows, &Row::width_fraction).size() == 1 &&
         std::all_of(rows.begin(), rows.end(), [&](const Row& r) { return r.boundary == rows.front().boundary; });
}

namespace {

struct Profile {
  std::string label;
  double strain = 0;
  std::vector<double> y, p, mean;
};

std::vector<Profile> profiles_of(const ReportContext& c, const std::string& run_id) {
  std::map<std::string, Profile> m;
  sweep::Store store(c.db, sweep::Store::Mode::read);
  sweep::Stmt s(store.db(), "SELECT label, strain, position, pore_pressure, sigma_mean FROM profiles WHERE run_id = ?1 "
                            "ORDER BY label, idx");
  s.bind(1, run_id);
  while (s.step()) {
    Profile& p = m[s.text(0)];
    p.label = s.text(0);
    p.strain = s.real(1);
    p.y.push_back(s.real(2));
    p.p.push_back(s.real(3));
    p.mean.push_back(s.real(4));
  }
  std::vector<Profile> v;
  for (auto& [k, p] : m) v.push_back(std::move(p));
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

}  // namespace

void fig5_write(ReportContext& c) {
  const auto rows = shear::rows_of(c);
  auto curves = shear::curves_of(rows);
  std::sort(curves.begin(), curves.end(), [](const auto& a, const auto& b) { return a.rate_1_s > b.rate_1_s; });
  const Row& r0 = rows.front();
  std::string rates;
  for (const auto& k : curves) rates += fmt::format("{}{:g}", rates.empty() ? "" : ", ", k.rate_1_s);
  c.md << fmt::format(
      "## Fig. 5a: shear strength against A' = η ε̇ L²/(4k)\n\n"
      "σN = {:g} MPa, L0/L = {:.4f} ({} rows of {} spacings), `{}` surfaces, h = {:g} GPa, b = {:g}, `{}` rule; "
      "rates {} 1/s (k scaled with the rate so that A' is the same); {} runs.\n\n",
      r0.sigma_n_Pa / 1e6, r0.width_fraction, r0.layer_rows, r0.spacings, r0.boundary, r0.hardening_Pa / 1e9, r0.b,
      r0.rule, rates, rows.size());

  // the mean curve over rates and the spread between rates at equal A'
  const auto A = shear::levels([&] {
    std::vector<Row> w;
    for (const Row& r : rows)
      if (!r.undrained) w.push_back(r);
    return w;
  }(), &Row::a_prime_Pa);
  std::vector<double> mean(A.size(), 0.0);
  std::vector<int> count(A.size(), 0);
  double spread = 0, spread_A = NAN;
  for (std::size_t i = 0; i < A.size(); ++i) {
    std::vector<double> v;
    for (const auto& k : curves)
      for (const Row* r : k.points)
        if (shear::same(r->a_prime_Pa, A[i])) v.push_back(r->tau_Pa);
    for (double x : v) mean[i] += x;
    count[i] = int(v.size());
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
  const bool minimum = depth > 3 * spread && imin > 0;
  const double fall = (mean.back() - mean.front()) / mean.back();

  c.md << "| A' (MPa) |";
  for (const auto& k : curves) c.md << fmt::format(" τc at {:g} 1/s (MPa) | first failure (MPa) |", k.rate_1_s);
  c.md << " spread between rates | continuum (MPa) |\n|---|";
  for (std::size_t k = 0; k < curves.size(); ++k) c.md << "---|---|";
  c.md << "---|---|\n";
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
    c.md << fmt::format(" {} | {} |\n", sp, cont);
  }
  c.md << "| k = 0 |";
  for (const auto& k : curves)
    c.md << (k.undrained ? fmt::format(" {:.3f} | {:.3f} |", k.undrained->tau_Pa / 1e6, k.undrained->first_Pa / 1e6) : " – | – |");
  c.md << " | |\n\n";

  // eq. 15 per rate
  std::vector<shear::Eq15> fits;
  for (const auto& k : curves) {
    if (k.points.size() < 8) continue;
    fits.push_back(shear::fit_eq15(k, 200));
    c.summary["fig5"]["fits"][fmt::format("{:g}", k.rate_1_s)] = fit::to_json(fits.back().full);
  }
  c.md << fmt::format(
      "**Minimum.** The spread between the rates at equal A' is at most {:.2f} % (at A' = {:.3g} MPa). {}\n\n",
      100 * spread, spread_A / 1e6,
      minimum ? fmt::format("The mean curve has an interior minimum at A' = {:.3g} MPa, {:.2f} % deep: {:.1f} times that spread.",
                            A[imin] / 1e6, 100 * depth, depth / spread)
              : fmt::format("The curve has no interior minimum deeper than three times that spread (the deepest dip is "
                            "{:.3f} %): τc falls monotonically, by {:.1f} %, from A' = {:.3g} MPa to {:.3g} MPa and then "
                            "stays level, as the continuum limit of ../shared/spec/model.md sec. 11c item 18 does (its "
                            "values are in the table; they apply at h = 2 GPa, L0/L = 0.052, σN = 41.7 MPa). The "
                            "study shows none at its resolution ({} row spacings, {} layer rows) and at each of its rates "
                            "(the fastest {:.0f}× the slowest); docs/results.md sets the resolutions side by side.",
                            100 * depth, 100 * fall, A.back() / 1e6, A.front() / 1e6, r0.spacings, r0.layer_rows,
                            curves.size() > 1 ? curves.front().rate_1_s / curves.back().rate_1_s : 1.0));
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
      if (k < fits.size() && curves[k].points.size() >= 8) {
        const auto g = fit::log_grid(A.front(), A.back(), 200);
        ss.push_back(series(g, shear::eq15_curve(fits[k], g), 1e6, 1e6, fmt::format("eq. 15, {:g} 1/s", curves[k].rate_1_s),
                            k ? "--" : "-", kColors[k]));
      }
    }
    if (shear::same(r0.hardening_Pa, 2e9) && std::abs(r0.sigma_n_Pa - 41.7e6) < 1e3) {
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
  if (picks.empty() || picks.front().prof[0].y.empty()) {
    c.md << "No profiles are stored for these runs (set `output.profile_every_strain` to draw Fig. 5b and Fig. 6).\n\n";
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
                                : fmt::format("no (deepest dip {:.3f} %, the rate spread {:.2f} %); the continuum limit has none either",
                                              100 * depth, 100 * spread));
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

}  // namespace hca::cli
