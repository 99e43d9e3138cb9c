// The fact table of `hca report` for every shear study (docs/results.md, "Verdict rules";
// fit/shear_facts.hpp): the paper's pressure facts F1-F6 on the runs at sigma_N = 41.7 MPa with
// waterproof surfaces, per interface setting (h, Y0), and the strength facts S1-S5 from the numbers
// the figure sections wrote before it (report.json's fig4, fig5 and fig7). Over several settings
// (a scan of h) it adds the rule's trace and the chosen h.
#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/report_shear.hpp"
#include "fit/shear_facts.hpp"
#include "sweep/query.hpp"

namespace hca::cli {

using shear::Row;
namespace facts = fit::facts;

namespace {

constexpr double kPaperSigmaN = 41.7e6, kPaperWidth = 0.052;

struct Setting {
  double h_Pa = 0, yield_Pa = 0;
  bool operator<(const Setting& o) const { return std::tie(yield_Pa, h_Pa) < std::tie(o.yield_Pa, o.h_Pa); }
};

bool paper_setting(const Row& r, double width) {
  return std::abs(r.sigma_n_Pa / kPaperSigmaN - 1) <= 0.01 && r.boundary == "impermeable" && shear::same(r.width_fraction, width);
}

// The layer width the pressure facts use: the study's L0/L nearest the paper's 0.052.
double facts_width(const std::vector<Row>& rows) {
  double best = NAN;
  for (const Row& r : rows)
    if (std::abs(r.sigma_n_Pa / kPaperSigmaN - 1) <= 0.01 && r.boundary == "impermeable" &&
        (!std::isfinite(best) || std::abs(std::log(r.width_fraction / kPaperWidth)) < std::abs(std::log(best / kPaperWidth))))
      best = r.width_fraction;
  return best;
}

facts::RunRecord record_of(const ReportContext& c, const Row& r) {
  auto at = [&](const char* col) { return c.table.has(col) ? c.table.column(col)[r.table_row] : NAN; };
  facts::RunRecord x;
  x.run_id = r.run_id;
  x.a_prime_Pa = r.undrained ? NAN : r.a_prime_Pa;
  x.rate_1_s = r.rate_1_s;
  x.centre_start_Pa = at("layer_centre_pore_pressure_stage2_start_Pa");
  x.centre_peak_Pa = at("layer_centre_pore_pressure_at_peak_Pa");
  x.bottom_peak_Pa = at("layer_bottom_edge_pore_pressure_at_peak_Pa");
  x.top_peak_Pa = at("layer_top_edge_pore_pressure_at_peak_Pa");
  x.blocks_start_Pa = at("blocks_pore_pressure_stage2_start_Pa");
  x.blocks_peak_Pa = at("blocks_pore_pressure_at_peak_Pa");
  x.eff_centre_Pa = at("layer_centre_effective_mean_stress_pre_peak_Pa");
  x.eff_bottom_Pa = at("layer_bottom_edge_effective_mean_stress_pre_peak_Pa");
  x.eff_top_Pa = at("layer_top_edge_effective_mean_stress_pre_peak_Pa");
  x.layer_rows = r.layer_rows;
  return x;
}

// Every stored run's status at each setting (the report's table holds only status ok): runs at the
// paper's sigma_N and surfaces, all statuses, by setting.
std::map<Setting, std::map<std::string, int>> statuses_by_setting(const ReportContext& c, double width) {
  std::map<Setting, std::map<std::string, int>> out;
  sweep::Store store(c.db, sweep::Store::Mode::read);
  for (const sweep::StoredRun& r : sweep::study_runs(store, sweep::RunSelection::all)) {
    if (r.kind != "shear" || r.status == "pending" || r.status == "running") continue;
    const auto& s = r.scene;
    const auto num = [&](const char* k) { return s.contains(k) ? s.at(k).get<double>() : NAN; };
    const std::string top = s.contains("fluid.boundary_top") ? s.at("fluid.boundary_top").get<std::string>() : "impermeable";
    const nlohmann::json layout = derived_values(s);
    if (std::abs(num("loading.normal_stress") / kPaperSigmaN - 1) > 0.01 || top != "impermeable" ||
        !shear::same(layout.at("interface_width_fraction").get<double>(), width))
      continue;
    ++out[{num("interface.hardening_modulus"), num("interface.yield_stress")}][r.status];
  }
  return out;
}

std::string cell(const facts::Verdict& v) { return facts::state_text(v.state); }

void table(ReportContext& c, const std::vector<facts::Verdict>& v) {
  c.md << "| fact | the paper | measured | holds when | verdict |\n|---|---|---|---|---|\n";
  for (const auto& f : v)
    c.md << fmt::format("| {} | {} | {} | {} | **{}** |\n", f.id, f.paper, f.measured.empty() ? "–" : f.measured, f.threshold,
                        cell(f));
  c.md << "\n";
}

nlohmann::json to_json(const std::vector<facts::Verdict>& v) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& f : v) j[f.id] = {{"verdict", facts::state_text(f.state)}, {"measured", f.measured}, {"rule", f.threshold}};
  return j;
}

// The strength facts' inputs from the figure sections' numbers (report.json), and S5 from the rows.
facts::StrengthInputs strength_inputs(const ReportContext& c, const std::vector<Row>& rows) {
  facts::StrengthInputs s;
  const nlohmann::json& j = c.summary;
  if (j.contains("fig4") && j["fig4"].contains("fits") && j["fig4"]["fits"].contains("dilatancy"))
    s.q = j["fig4"]["fits"]["dilatancy"]["parameters"]["q"]["value"].get<double>();
  // S2 compares a minimum with the rate-to-rate spread: it needs two rates (a fit per rate)
  if (j.contains("fig5") && j["fig5"].contains("interior_minimum") && j["fig5"].contains("fits") &&
      j["fig5"]["fits"].size() >= 2) {
    s.minimum = j["fig5"]["interior_minimum"].get<bool>();
    s.dip = j["fig5"].value("deepest_dip", NAN);
    s.spread = j["fig5"].value("rate_spread", NAN);
  }
  if (j.contains("fig7") && j["fig7"].contains("checks")) {
    const bool by_sigma = j["fig7"]["panel"] == "7a";
    for (const auto& k : j["fig7"]["checks"])
      if (k["boundary"] == "impermeable" && by_sigma) {
        s.merge_spread = k["merge_ratio_minus_1"].get<double>();
        s.amplitude_falls = k["amplitude_falls_with_level"].get<bool>();
      }
    if (!by_sigma && j["fig7"].contains("dependence") && j["fig7"]["dependence"].contains("impermeable")) {
      const auto& d = j["fig7"]["dependence"]["impermeable"];
      auto m = [&](const char* q) -> std::optional<double> {
        if (!d.contains(q) || !d[q]["m"].is_number()) return std::nullopt;
        const double v = d[q]["m"].get<double>();
        return std::isfinite(v) ? std::optional<double>(v) : std::nullopt;
      };
      s.m_high = m("τ0 + τ1 (MPa)");
      s.m_low = m("τ0 + τ2 (MPa)");
    }
  }
  // S5: the k = 0 runs of the two surface conditions at equal sigma_N, width, rate and interface
  for (const Row& a : rows)
    for (const Row& b : rows)
      if (a.undrained && b.undrained && a.boundary == "held" && b.boundary == "impermeable" &&
          shear::same(a.sigma_n_Pa, b.sigma_n_Pa) && shear::same(a.width_fraction, b.width_fraction) &&
          shear::same(a.rate_1_s, b.rate_1_s) && shear::same(a.hardening_Pa, b.hardening_Pa) &&
          (!s.held_k0_Pa || std::abs(a.tau_Pa / b.tau_Pa - 1) > std::abs(*s.held_k0_Pa / *s.impermeable_k0_Pa - 1))) {
        s.held_k0_Pa = a.tau_Pa;  // the largest difference over the pairs
        s.impermeable_k0_Pa = b.tau_Pa;
      }
  return s;
}

// The plastic shear strain to fracture of the layer's uniaxial diagram at h (docs/model.md,
// "Hardening"): yield where sigma (1/sqrt(3) - beta/3) = Y0, fracture at sigma_c, so
// gamma_p = (sigma_c (1/sqrt(3) - beta/3) - Y0) / h (0.27 % at Y0 = 21.7 MPa, h = 2 GPa).
double plastic_strain_to_fracture(double sigma_c, double beta, double yield, double h) {
  return (sigma_c * (1 / std::sqrt(3.0) - beta / 3) - yield) / h;
}

void facts_write(ReportContext& c) {
  const auto rows = shear::rows_of(c);
  const double width = facts_width(rows);
  std::map<Setting, std::vector<const Row*>> by;
  for (const Row& r : rows)
    if (std::isfinite(width) && paper_setting(r, width)) by[{r.hardening_Pa, r.yield_Pa}].push_back(&r);
  const auto statuses = statuses_by_setting(c, width);
  for (const auto& [k, n] : statuses) by[k];  // a setting none of whose runs ended ok is a setting too

  c.md << "## The paper's shear facts\n\n"
          "The verdict rules of docs/results.md (\"Verdict rules\"), judged on every run at a fact's points: the pressure "
          "facts F1–F6 on the runs at σN = 41.7 MPa with waterproof surfaces";
  if (std::isfinite(width)) c.md << fmt::format(" (L0/L = {:.4f})", width);
  c.md << ", the strength facts S1–S5 on the figure sections' numbers above. F1, F2, F3 and F5 choose the interface "
          "hardening h; F4, F6 and S1–S5 are predictions. Runs that stopped without band fracture "
          "(`drop_without_band`) or at a limit are left out of the facts; the count is given per setting.\n\n";

  // the noise measure over every setting's pairs of rates
  facts::Noise noise;
  for (const auto& [k, v] : by) {
    std::vector<facts::RunRecord> rs;
    for (const Row* r : v) rs.push_back(record_of(c, *r));
    const facts::Noise n = facts::noise_of(rs);
    noise.pairs += n.pairs;
    noise.centre_ratio = std::max(noise.centre_ratio, n.centre_ratio);
    noise.blocks_ratio = std::max(noise.blocks_ratio, n.blocks_ratio);
  }
  std::vector<std::string> widened_why;
  const facts::Thresholds t = facts::widened({}, noise, widened_why);
  if (noise.pairs > 0) {
    c.md << fmt::format("**Noise measure** ({} points at two rates): the layer centre's peak/start ratio differs by up to "
                        "{:.2g} %, the blocks' by up to {:.2g} %. ",
                        noise.pairs, 100 * noise.centre_ratio, 100 * noise.blocks_ratio);
    if (widened_why.empty()) c.md << "Every threshold is wider than the noise: they stand.\n\n";
    else {
      c.md << "Widened once:";
      for (const auto& w : widened_why) c.md << " " << w << ";";
      c.md << "\n\n";
    }
  }
  c.summary["facts"]["noise"] = {{"pairs", noise.pairs}, {"centre_ratio", noise.centre_ratio}, {"blocks_ratio", noise.blocks_ratio},
                                 {"widened", widened_why}};
  c.summary["facts"]["thresholds"] = {{"zero", t.zero}, {"change", t.change}, {"almost_zero", t.almost_zero},
                                      {"uniform", t.uniform}, {"edge_excess", t.edge_excess}};
  c.summary["facts"]["width_fraction"] = width;

  std::vector<facts::Setting> settings, unwidened;  // at the thresholds in force, and as committed
  const facts::StrengthInputs strength = strength_inputs(c, rows);
  for (const auto& [k, v] : by) {
    std::vector<facts::RunRecord> rs;
    for (const Row* r : v) rs.push_back(record_of(c, *r));
    facts::Setting s;
    s.h_Pa = k.h_Pa;
    s.yield_Pa = k.yield_Pa;
    s.facts = facts::pressure_facts(rs, {});
    unwidened.push_back(s);
    s.facts = facts::pressure_facts(rs, t);
    std::string left;
    if (const auto it = statuses.find(k); it != statuses.end())
      for (const auto& [status, n] : it->second) {
        s.runs += n;
        if (status == "ok") s.band_runs += n;
        else left += fmt::format("{}{} {}", left.empty() ? "" : ", ", n, status);
      }
    c.md << fmt::format("### h = {:g} GPa, Y0 = {:g} MPa\n\n{} run{}, {} in band fracture{}.\n\n", k.h_Pa / 1e9,
                        k.yield_Pa / 1e6, s.runs, s.runs == 1 ? "" : "s", s.band_runs,
                        left.empty() ? "" : " (left out: " + left + ")");
    std::vector<facts::Verdict> shown = s.facts;
    if (by.size() == 1)
      for (auto& f : facts::strength_facts(strength, t)) shown.push_back(f);
    table(c, shown);
    const std::string key = fmt::format("h={:g},Y0={:g}", k.h_Pa, k.yield_Pa);
    c.summary["facts"]["settings"][key] = {{"h_Pa", k.h_Pa}, {"yield_Pa", k.yield_Pa}, {"runs", s.runs},
                                           {"band_runs", s.band_runs}, {"facts", to_json(shown)}};
    unwidened.back().runs = s.runs;
    unwidened.back().band_runs = s.band_runs;
    settings.push_back(std::move(s));
  }
  if (by.empty()) {
    c.md << "No run at σN = 41.7 MPa with waterproof surfaces: the pressure facts are not testable here.\n\n";
    const auto v = facts::strength_facts(strength, t);
    table(c, v);
    c.summary["facts"]["strength"] = to_json(v);
  } else if (by.size() > 1) {
    c.md << "Over several settings the strength facts are not judged (each figure section draws one interface).\n\n";
  }
  if (settings.size() < 2) return;

  // the rule's trace and the choice
  c.md << "### The rule that picks h\n\nAdmissible: F1, F2, F3 and F5 hold, and every run ends in band fracture.\n\n"
          "| h (GPa) | Y0 (MPa) | F1 | F2 | F3 | F5 | band fracture | admissible | (F4, F6) |";
  const bool was_widened = !widened_why.empty();
  if (was_widened) c.md << " admissible at the committed thresholds |";
  c.md << "\n|---|---|---|---|---|---|---|---|---|" << (was_widened ? "---|" : "") << "\n";
  nlohmann::json trace = nlohmann::json::array();
  for (std::size_t i = 0; i < settings.size(); ++i) {
    const auto& s = settings[i];
    std::map<std::string, std::string> st;
    for (const auto& f : s.facts) st[f.id] = facts::state_text(f.state);
    c.md << fmt::format("| {:g} | {:g} | {} | {} | {} | {} | {} of {} | {} | {}, {} |", s.h_Pa / 1e9, s.yield_Pa / 1e6, st["F1"],
                        st["F2"], st["F3"], st["F5"], s.band_runs, s.runs, s.admissible() ? "**yes**" : "no", st["F4"], st["F6"]);
    if (was_widened) c.md << (unwidened[i].admissible() ? " yes |" : " no |");
    c.md << "\n";
    trace.push_back({{"h_Pa", s.h_Pa}, {"yield_Pa", s.yield_Pa}, {"F1", st["F1"]}, {"F2", st["F2"]}, {"F3", st["F3"]},
                     {"F5", st["F5"]}, {"F4", st["F4"]}, {"F6", st["F6"]}, {"runs", s.runs}, {"band_runs", s.band_runs},
                     {"admissible", s.admissible()}, {"admissible_unwidened", unwidened[i].admissible()}});
  }
  c.summary["facts"]["trace"] = trace;
  const facts::Choice ch = facts::choose_h(settings);
  if (was_widened) {
    const facts::Choice cu = facts::choose_h(unwidened);
    c.md << fmt::format("\nAt the committed (unwidened) thresholds the rule gives h = {:.3g} GPa: {}.\n",
                        cu.h_Pa / 1e9, std::abs(cu.h_Pa / ch.h_Pa - 1) < 1e-9 ? "the same choice" : "a different choice");
    c.summary["facts"]["choice_unwidened_h_Pa"] = cu.h_Pa;
  }
  const Row* r0 = nullptr;
  for (const auto& [k, v] : by)
    if (!v.empty() && !r0) r0 = v.front();
  nlohmann::json choice = {{"any_admissible", ch.any_admissible}, {"how", ch.how}};
  if (ch.any_setting) {
    sweep::Store store(c.db, sweep::Store::Mode::read);
    double sigma_c = NAN, beta = NAN;
    for (const sweep::StoredRun& r : sweep::study_runs(store, sweep::RunSelection::ok))
      if (r0 && r.run_id == r0->run_id) {
        sigma_c = r.scene.at("interface.compressive_strength").get<double>();
        beta = r.scene.at("interface.internal_friction").get<double>();
      }
    const double gp = plastic_strain_to_fracture(sigma_c, beta, ch.yield_Pa, ch.h_Pa);
    const double yield_fraction = ch.yield_Pa / (sigma_c * (1 / std::sqrt(3.0) - beta / 3));
    c.md << fmt::format("\n**Chosen: h = {:.3g} GPa** (Y0 = {:g} MPa), {}", ch.h_Pa / 1e9, ch.yield_Pa / 1e6, ch.how);
    c.md << fmt::format(". On the layer's uniaxial diagram (yield at {:.2f} σc, fracture at σc = {:g} MPa, β = {:g}) it is a "
                        "plastic shear strain to fracture of {:.3g} %.\n\n",
                        yield_fraction, sigma_c / 1e6, beta, 100 * gp);
    choice.update({{"h_Pa", ch.h_Pa}, {"yield_Pa", ch.yield_Pa}, {"yield_fraction_of_sigma_c", yield_fraction},
                   {"plastic_strain_to_fracture", gp}});
    if (ch.any_admissible) choice.update({{"h_lo_Pa", ch.h_lo_Pa}, {"h_hi_Pa", ch.h_hi_Pa}});
  } else {
    c.md << "\nNo setting has every run in band fracture: no h is chosen.\n\n";
  }
  c.summary["facts"]["choice"] = choice;
}

bool facts_applies(const ReportContext& c) { return shear::is_shear_study(c); }

}  // namespace

std::vector<ReportSection> shear_facts_report_sections() { return {{"shear", "facts", facts_applies, facts_write}}; }

}  // namespace hca::cli
