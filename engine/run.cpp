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

}  // namespace

RunResult run_scene(const Scene& scene, const RunOptions& opt) {
  using clock = std::chrono::steady_clock;
  Simulation sim(scene);
  const auto derived = sim.derived();
  if (opt.print_stages) {
    std::string st;
    for (const auto& s : sim.stages().names()) st += (st.empty() ? "" : " -> ") + s;
    std::cerr << fmt::format("hca: {} elements, {} pairs, dt = {:.4g} s; stages: {}\n",
                             sim.elements().size(), sim.pairs().size(), sim.dt(), st);
  }

  const double sign = scene.loading.sign;  // measure stress and strain in the loading sense
  const double dt = sim.dt();
  std::int64_t every = scene.limits.series_every;
  if (every <= 0) {
    const double peak_strain_guess =
        1.5 * scene.solid.compressive_strength_Pa / scene.solid.young_modulus_Pa;
    const double steps_guess =
        scene.loading.ramp_time_s / dt + peak_strain_guess / (scene.loading.strain_rate_1_s * dt);
    every = std::max<std::int64_t>(1, std::int64_t(steps_guess / 1000));
  }

  RunResult res;
  res.series.columns = {"time_s",        "axial_strain",   "axial_stress_Pa",
                        "lateral_strain", "broken_pairs",  "kinetic_energy_J",
                        "internal_work_J", "external_work_J", "damping_work_J"};
  double peak = 0, strain_at_peak = 0, first_failure = NAN, first_failure_strain = NAN;
  std::string status, message;
  std::size_t next_snapshot = 0;
  const auto t0 = clock::now();

  auto record = [&](double strain, double stress) {
    const auto& en = sim.energy();
    res.series.rows.push_back({sim.time(), strain, stress, sim.strain_xx_mid(),
                               double(sim.broken_pairs()), sim.kinetic_energy(),
                               en.internal_work, en.external_work, en.damping_work});
  };

  while (true) {
    sim.step();
    const double strain = sign * sim.strain_yy();
    const double stress = sign * sim.sigma_yy_platens();
    if (stress > peak) {
      peak = stress;
      strain_at_peak = strain;
    }
    if (std::isnan(first_failure) && sim.broken_pairs() > 0) {
      first_failure = stress;
      first_failure_strain = strain;
    }
    const std::int64_t n = sim.steps();
    if (n % every == 0) record(strain, stress);
    while (opt.on_snapshot && next_snapshot < opt.snapshot_strains.size() &&
           strain >= opt.snapshot_strains[next_snapshot]) {
      opt.on_snapshot(sim, fmt::format("strain_{:.6g}", opt.snapshot_strains[next_snapshot]));
      ++next_snapshot;
    }
    if (n % 64 == 0 && (!sim.state_finite() || !std::isfinite(stress))) {
      status = "unstable";
      message = fmt::format("non-finite state at step {} (t = {:.4g} s)", n, sim.time());
      break;
    }
    if (sim.broken_pairs() > 0 && stress < scene.limits.stop_drop_fraction * peak) {
      status = "ok";
      message = fmt::format("stress fell below {} of its peak", scene.limits.stop_drop_fraction);
      break;
    }
    if (strain >= scene.limits.max_strain) {
      status = "max_strain";
      message = fmt::format("reached run.max_strain = {}", scene.limits.max_strain);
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
  record(sign * sim.strain_yy(), sign * sim.sigma_yy_platens());
  if (opt.on_snapshot) opt.on_snapshot(sim, "end");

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
  res.summary = {{"run_id", run_id(scene)},
                 {"scene", scene.resolved},
                 {"derived", derived},
                 {"outcomes", res.outcomes},
                 {"provenance", provenance()}};
  if (!opt.out_dir.empty()) {
    std::filesystem::create_directories(opt.out_dir);
    write_series_csv(opt.out_dir / "series.csv", res.series);
    std::ofstream(opt.out_dir / "summary.json") << res.summary.dump(2) << "\n";
  }
  return res;
}

}  // namespace hca
