#include "engine/run.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>

#include "engine/simulation.hpp"

#ifndef HCA_GIT_DESCRIBE
#define HCA_GIT_DESCRIBE "unknown"
#endif

namespace hca {

nlohmann::json provenance() {
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  return {{"code_version", HCA_GIT_DESCRIBE},
          {"model_version", kModelVersion},
          {"host", host},
          {"compiler", fmt::format("gcc {}.{}.{}", __GNUC__, __GNUC_MINOR__, __GNUC_PATCHLEVEL__)}};
}

namespace {

void write_series_csv(const std::filesystem::path& path, const Series& s) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write " + path.string());
  for (std::size_t c = 0; c < s.columns.size(); ++c) f << (c ? "," : "") << s.columns[c];
  f << "\n";
  for (const auto& row : s.rows) {
    for (std::size_t c = 0; c < row.size(); ++c) f << (c ? "," : "") << fmt::format("{:.10g}", row[c]);
    f << "\n";
  }
}

void write_profiles_csv(const std::filesystem::path& path, const std::vector<ProbeProfile>& ps) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write " + path.string());
  const ProbeProfile names;
  const ProbeProfile& first = ps.empty() ? names : ps.front();
  f << "label," << first.strain_name << "," << first.stress_name << "," << first.coordinate
    << ",pore_pressure_Pa,sigma_mean_Pa\n";
  for (const auto& p : ps)
    for (std::size_t k = 0; k < p.x.size(); ++k)
      f << p.label << "," << fmt::format("{:.10g},{:.10g},{:.10g},{:.10g},{:.10g}\n", p.strain,
                                         p.stress, p.x[k], p.pressure[k], p.mean[k]);
}

}  // namespace

RunResult run_scene(const Scene& scene, const RunOptions& opt) {
  using clock = std::chrono::steady_clock;
  Simulation sim(scene);
  Protocol& protocol = sim.protocol();
  const auto derived = sim.derived();
  if (opt.print_stages) {
    std::string st;
    for (const auto& s : sim.stages().names()) st += (st.empty() ? "" : " -> ") + s;
    std::cerr << fmt::format("hca: {} elements, {} pairs, dt = {:.4g} s; stages: {}\n",
                             sim.elements().size(), sim.pairs().size(), sim.dt(), st);
  }

  std::int64_t every = scene.limits.series_every;
  if (every <= 0) every = std::max<std::int64_t>(1, protocol.steps_guess(sim) / 1000);

  RunResult res;
  const std::vector<SeriesColumn> columns = protocol.series_columns(sim);
  res.series.columns = {"time_s"};
  for (const auto& c : columns) res.series.columns.push_back(c.name);
  double peak = 0, strain_at_peak = 0, first_failure = NAN, first_failure_strain = NAN;
  std::string status, message;
  std::size_t next_snapshot = 0;
  const auto t0 = clock::now();
  const bool fluid = scene.fluid.has_value();
  const std::uint32_t probe = protocol.probe_element();
  const double mass0 = fluid ? sim.total_fluid_mass() : 0.0;
  double peak_probe_pressure = fluid ? sim.elements().pore_pressure[probe] : NAN;
  double probe_pressure_at_peak = peak_probe_pressure;
  std::vector<ProbeProfile> profiles;
  ProbeProfile at_peak;
  at_peak.label = "peak";
  const double profile_every = scene.limits.profile_every_strain;
  double next_profile = profile_every;
  const double profile_dt = scene.limits.profile_every_time;
  double next_profile_time = profile_dt;
  std::size_t next_listed = 0;  // the next of output.profile_strains

  FieldSnapshot peak_snapshot;
  bool peak_armed = false;  // a new peak was reached and not yet captured
  double next_progress = opt.progress_every_s;

  auto record = [&]() {
    std::vector<double> row;
    row.reserve(columns.size() + 1);
    row.push_back(sim.time());
    for (const auto& c : columns) row.push_back(c.value(sim));
    res.series.rows.push_back(std::move(row));
  };

  while (true) {
    sim.step();
    protocol.after_step(sim);
    const Reading now = protocol.reading(sim);
    const double strain = now.strain, stress = now.stress;
    if (stress > peak) {
      peak_armed = opt.snapshot_at_peak && opt.on_snapshot;
      peak = stress;
      strain_at_peak = strain;
      at_peak.strain = strain;
      at_peak.stress = stress;
      protocol.take_profile(sim, at_peak);
      if (fluid) probe_pressure_at_peak = sim.elements().pore_pressure[probe];
    }
    if (fluid) peak_probe_pressure = std::max(peak_probe_pressure, sim.elements().pore_pressure[probe]);
    auto add_profile = [&](std::string label) {
      ProbeProfile p;
      p.label = std::move(label);
      p.strain = strain;
      p.stress = stress;
      protocol.take_profile(sim, p);
      profiles.push_back(std::move(p));
    };
    if (profile_every > 0 && strain >= next_profile) {
      add_profile(fmt::format("strain_{:.6g}", next_profile));
      next_profile += profile_every;
    }
    while (next_listed < scene.limits.profile_strains.size() &&
           strain >= scene.limits.profile_strains[next_listed]) {
      add_profile(fmt::format("strain_{:.6g}", scene.limits.profile_strains[next_listed]));
      ++next_listed;
    }
    if (profile_dt > 0 && sim.time() >= next_profile_time) {
      add_profile(fmt::format("time_{:.6g}", next_profile_time));
      next_profile_time += profile_dt;
    }
    if (std::isnan(first_failure) && sim.broken_pairs() > 0) {
      first_failure = stress;
      first_failure_strain = strain;
    }
    if (peak_armed && stress < (1 - 1e-3) * peak) {
      peak_snapshot = sim.snapshot("peak");
      peak_armed = false;
    }
    const std::int64_t n = sim.steps();
    if (n % every == 0) record();
    if (opt.on_progress && n % 256 == 0) {
      const double w = std::chrono::duration<double>(clock::now() - t0).count();
      if (w >= next_progress) {
        opt.on_progress({strain, stress, sim.time(), w, double(n) / w, n});
        next_progress = w + opt.progress_every_s;
      }
    }
    while (opt.on_snapshot && next_snapshot < opt.snapshot_strains.size() &&
           strain >= opt.snapshot_strains[next_snapshot]) {
      opt.on_snapshot(sim.snapshot(fmt::format("strain_{:.6g}", opt.snapshot_strains[next_snapshot])));
      ++next_snapshot;
    }
    if (n % 64 == 0 && (!sim.state_finite() || !std::isfinite(stress))) {
      status = "unstable";
      message = fmt::format("non-finite state at step {} (t = {:.4g} s)", n, sim.time());
      break;
    }
    // Runaway energy: the kinetic energy cannot exceed the work the loading put in (fracture only
    // releases stored energy); 1.5x leaves room for the energy ledger's discretisation.
    if (n % 64 == 0) {
      const double ke = sim.kinetic_energy(), input = std::abs(sim.energy().external_work);
      if (ke > 1.5 * input + 1e-6) {
        status = "unstable";
        message = fmt::format("runaway energy at step {} (t = {:.4g} s): kinetic {:.3g} J > 1.5 x "
                              "the loading's work {:.3g} J", n, sim.time(), ke, input);
        break;
      }
    }
    const StopDecision d = protocol.stop(sim, now, {peak, sim.broken_pairs()});
    if (d.stop) {
      status = d.status;
      message = d.message;
      break;
    }
    if (scene.limits.max_time_s > 0 && sim.time() >= scene.limits.max_time_s) {
      status = "max_time";  // the run's duration, not a strength (a fit leaves it out)
      message = fmt::format("reached run.max_time = {} s", scene.limits.max_time_s);
      break;
    }
    if (n >= scene.limits.max_steps) {
      status = "max_steps";
      message = fmt::format("reached run.max_steps = {}", scene.limits.max_steps);
      break;
    }
    if (scene.limits.max_wall_s > 0 && n % 256 == 0 &&
        std::chrono::duration<double>(clock::now() - t0).count() > scene.limits.max_wall_s) {
      status = "timeout";
      message = fmt::format("exceeded output.max_wall_s = {} s", scene.limits.max_wall_s);
      break;
    }
  }
  const double wall = std::chrono::duration<double>(clock::now() - t0).count();
  record();
  if (!peak_snapshot.label.empty()) opt.on_snapshot(std::move(peak_snapshot));
  if (opt.on_snapshot) opt.on_snapshot(sim.snapshot("end"));

  const auto& en = sim.energy();
  const double ke = sim.kinetic_energy();
  const double balance = ke + en.internal_work + en.damping_work - en.external_work;
  const double scale = std::max({std::abs(en.external_work), std::abs(en.internal_work), 1e-300});
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  res.status = status;
  res.message = message;
  res.outcomes = {
      {"status", status},
      {"stop_reason", message},
      {"strength_Pa", status == "unstable" ? nlohmann::json(nullptr) : num(peak)},
      {"strain_at_peak", status == "unstable" ? nlohmann::json(nullptr) : num(strain_at_peak)},
      {"first_failure_stress_Pa", num(first_failure)},
      {"first_failure_strain", num(first_failure_strain)},
      {"broken_pairs", sim.broken_pairs()},
      {"steps", sim.steps()},
      {"simulated_time_s", sim.time()},
      {"wall_s", wall},
      {"element_steps_per_s", double(sim.elements().size()) * double(sim.steps()) / wall},
      {"energy_balance_error", num(balance / scale)},
  };
  const nlohmann::json derived_o = protocol.derived_outcomes(), protocol_o = protocol.outcomes(sim);
  for (const auto& [k, v] : derived_o.items()) res.outcomes[k] = v;
  for (const auto& [k, v] : protocol_o.items()) res.outcomes[k] = v;
  if (fluid) {
    const auto& fl = sim.fluid_ledger();
    const double mass = sim.total_fluid_mass();
    res.outcomes["peak_pore_pressure_centre_Pa"] = num(peak_probe_pressure);
    res.outcomes["pore_pressure_centre_at_peak_Pa"] = num(probe_pressure_at_peak);
    res.outcomes["fluid_mass_change_kg"] = mass - mass0;
    res.outcomes["fluid_reservoir_inflow_kg"] = fl.reservoir_inflow_kg;
    res.outcomes["fluid_mass_balance_error"] =
        num((mass - mass0 - fl.reservoir_inflow_kg) / std::max(mass0, 1e-300));
    res.outcomes["desaturated_elements"] = fl.floored_elements;
    res.outcomes["desaturation_element_steps"] = fl.ever_floored;
    res.outcomes["first_desaturation_time_s"] =
        fl.first_floor_time_s >= 0 ? nlohmann::json(fl.first_floor_time_s) : nlohmann::json(nullptr);
    res.outcomes["first_desaturation_x_m"] =
        fl.first_floor_time_s >= 0 ? nlohmann::json(fl.first_floor_x_m) : nlohmann::json(nullptr);
    res.outcomes["first_desaturation_y_m"] =
        fl.first_floor_time_s >= 0 ? nlohmann::json(fl.first_floor_y_m) : nlohmann::json(nullptr);
    res.outcomes["implicit_filtration_iterations"] = fl.implicit_iterations;
    res.outcomes["implicit_filtration_factorizations"] = fl.implicit_factorizations;
    res.outcomes["filtration_max_substeps"] = fl.max_substeps;
    res.outcomes["filtration_implicit_fallback_steps"] = fl.implicit_fallback_steps;
    // events that must not pass unnoticed: counted and reported with the outcomes
    res.outcomes["filtration_unconverged_steps"] = fl.implicit_unconverged_steps;
    res.outcomes["pressure_no_root_element_steps"] = fl.pressure_no_root;
    // an "ok" must be a trustworthy result: a run whose pore pressures were not solved ends as a
    // named failure (fits select status ok), its numbers kept for inspection
    if (status == "ok" && (fl.implicit_unconverged_steps > 0 || fl.pressure_no_root > 0)) {
      status = res.status = "fluid_unconverged";
      message = res.message = fmt::format(
          "{} implicit filtration solves missed their tolerance and {} element pressure updates "
          "had no root: the pore pressures are not trustworthy",
          fl.implicit_unconverged_steps, fl.pressure_no_root);
      res.outcomes["status"] = status;
      res.outcomes["stop_reason"] = message;
    }
  }
  res.summary = {{"run_id", run_id(scene)},
                 {"scene", scene.resolved},
                 {"derived", derived},
                 {"outcomes", res.outcomes},
                 {"provenance", provenance()}};
  if (!at_peak.x.empty()) profiles.push_back(at_peak);
  res.profiles = profiles;
  if (!opt.out_dir.empty()) {
    std::filesystem::create_directories(opt.out_dir);
    write_series_csv(opt.out_dir / "series.csv", res.series);
    write_profiles_csv(opt.out_dir / "profiles.csv", profiles);
    // the summary last, written whole under a temporary name and renamed: a summary.json beside
    // the other files is always this run's, complete
    const auto summary = opt.out_dir / "summary.json", tmp = opt.out_dir / "summary.json.tmp";
    {
      std::ofstream f(tmp);
      f << res.summary.dump(2) << "\n";
      f.close();
      if (!f) throw std::runtime_error("cannot write " + tmp.string());
    }
    std::filesystem::rename(tmp, summary);
  }
  return res;
}

}  // namespace hca
