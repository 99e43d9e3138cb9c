#include "engine/run.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>

#include "engine/protocol.hpp"
#include "engine/simulation.hpp"
#include "engine/validity.hpp"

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

void write_profiles_csv(const std::filesystem::path& path, const std::vector<ProbeProfile>& ps,
                        const ProtocolSpec& spec) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write " + path.string());
  ProbeProfile names;  // the header of a run without profiles: the kind's reading names
  names.strain_name = spec.strain_column;
  names.stress_name = spec.stress_column;
  const ProbeProfile& first = ps.empty() ? names : ps.front();
  f << "label," << first.strain_name << "," << first.stress_name << "," << first.coordinate
    << ",pore_pressure_Pa,sigma_mean_Pa\n";
  for (const auto& p : ps)
    for (std::size_t k = 0; k < p.x.size(); ++k)
      f << p.label << "," << fmt::format("{:.10g},{:.10g},{:.10g},{:.10g},{:.10g}\n", p.strain,
                                         p.stress, p.x[k], p.pressure[k], p.mean[k]);
}

nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

// One run: the simulation, what the loop tracks between steps (peak, first failure, profiles,
// snapshots, progress), and the parts a run is made of, each a named call of run_scene.
class RunLoop {
 public:
  using clock = std::chrono::steady_clock;
  RunLoop(const Scene& scene, const RunOptions& opt);
  void print_stages() const;
  void step_until_stop();
  RunResult finish();

 private:
  void record_row();
  void track_peak(const Reading& now);
  void take_profiles(const Reading& now);
  void track_failure(const Reading& now);
  void report_progress(const Reading& now);
  void take_snapshots(const Reading& now);
  bool stopped(const Reading& now);  // sets status_ and message_
  nlohmann::json outcomes() const;
  void add_fluid_outcomes(RunResult& res);
  void write_files(const RunResult& res) const;

  const Scene& scene_;
  const RunOptions& opt_;
  Simulation sim_;
  Protocol& protocol_;
  const nlohmann::json derived_;
  const std::vector<SeriesColumn> columns_;
  Series series_;
  std::int64_t every_ = 0;
  const bool fluid_;
  const std::uint32_t probe_;
  const double mass0_;
  double peak_ = 0, strain_at_peak_ = 0, first_failure_ = NAN, first_failure_strain_ = NAN;
  double peak_probe_pressure_ = NAN, probe_pressure_at_peak_ = NAN;
  std::string status_, message_;
  std::vector<ProbeProfile> profiles_;
  ProbeProfile at_peak_;
  double next_profile_ = 0, next_profile_time_ = 0;
  std::size_t next_listed_ = 0, next_snapshot_ = 0;  // the next of output.profile_strains, of the snapshots
  FieldSnapshot peak_snapshot_;
  bool peak_armed_ = false;  // a new peak was reached and not yet captured
  double next_progress_ = 0, wall_ = 0;
  clock::time_point t0_;
};

RunLoop::RunLoop(const Scene& scene, const RunOptions& opt)
    : scene_(scene),
      opt_(opt),
      sim_(scene),
      protocol_(sim_.protocol()),
      derived_(sim_.derived()),
      columns_(protocol_.series_columns(sim_)),
      fluid_(scene.fluid.has_value()),
      probe_(protocol_.probe_element()),
      mass0_(fluid_ ? sim_.total_fluid_mass() : 0.0) {
  every_ = scene.limits.series_every;
  if (every_ <= 0) every_ = std::max<std::int64_t>(1, protocol_.steps_guess(sim_) / 1000);
  series_.columns = {"time_s"};
  for (const auto& c : columns_) series_.columns.push_back(c.name);
  peak_probe_pressure_ = fluid_ ? sim_.elements().pore_pressure[probe_] : NAN;
  probe_pressure_at_peak_ = peak_probe_pressure_;
  at_peak_.label = "peak";
  next_profile_ = scene.limits.profile_every_strain;
  next_profile_time_ = scene.limits.profile_every_time;
  next_progress_ = opt.progress_every_s;
  t0_ = clock::now();
}

void RunLoop::print_stages() const {
  if (!opt_.print_stages) return;
  std::string st;
  for (const auto& s : sim_.stages().names()) st += (st.empty() ? "" : " -> ") + s;
  std::cerr << fmt::format("hca: {} elements, {} pairs, dt = {:.4g} s; stages: {}\n",
                           sim_.elements().size(), sim_.pairs().size(), sim_.dt(), st);
}

void RunLoop::record_row() {
  std::vector<double> row;
  row.reserve(columns_.size() + 1);
  row.push_back(sim_.time());
  for (const auto& c : columns_) row.push_back(c.value(sim_));
  series_.rows.push_back(std::move(row));
}

void RunLoop::track_peak(const Reading& now) {
  if (now.stress > peak_) {
    peak_armed_ = opt_.snapshot_at_peak && opt_.on_snapshot;
    peak_ = now.stress;
    strain_at_peak_ = now.strain;
    at_peak_.strain = now.strain;
    at_peak_.stress = now.stress;
    protocol_.take_profile(sim_, at_peak_);
    if (fluid_) probe_pressure_at_peak_ = sim_.elements().pore_pressure[probe_];
  }
  if (fluid_) peak_probe_pressure_ = std::max(peak_probe_pressure_, sim_.elements().pore_pressure[probe_]);
}

void RunLoop::take_profiles(const Reading& now) {
  auto add_profile = [&](std::string label) {
    ProbeProfile p;
    p.label = std::move(label);
    p.strain = now.strain;
    p.stress = now.stress;
    protocol_.take_profile(sim_, p);
    profiles_.push_back(std::move(p));
  };
  const RunLimits& lim = scene_.limits;
  if (lim.profile_every_strain > 0 && now.strain >= next_profile_) {
    add_profile(fmt::format("strain_{:.6g}", next_profile_));
    next_profile_ += lim.profile_every_strain;
  }
  while (next_listed_ < lim.profile_strains.size() && now.strain >= lim.profile_strains[next_listed_]) {
    add_profile(fmt::format("strain_{:.6g}", lim.profile_strains[next_listed_]));
    ++next_listed_;
  }
  if (lim.profile_every_time > 0 && sim_.time() >= next_profile_time_) {
    add_profile(fmt::format("time_{:.6g}", next_profile_time_));
    next_profile_time_ += lim.profile_every_time;
  }
}

// The first broken pair's reading, and the field snapshot just past a peak.
void RunLoop::track_failure(const Reading& now) {
  if (std::isnan(first_failure_) && sim_.broken_pairs() > 0) {
    first_failure_ = now.stress;
    first_failure_strain_ = now.strain;
  }
  if (peak_armed_ && now.stress < (1 - 1e-3) * peak_) {
    peak_snapshot_ = sim_.snapshot("peak");
    peak_armed_ = false;
  }
}

void RunLoop::report_progress(const Reading& now) {
  const std::int64_t n = sim_.steps();
  if (!opt_.on_progress || n % 256 != 0) return;
  const double w = std::chrono::duration<double>(clock::now() - t0_).count();
  if (w < next_progress_) return;
  opt_.on_progress({now.strain, now.stress, sim_.time(), w, double(n) / w, n});
  next_progress_ = w + opt_.progress_every_s;
}

void RunLoop::take_snapshots(const Reading& now) {
  while (opt_.on_snapshot && next_snapshot_ < opt_.snapshot_strains.size() &&
         now.strain >= opt_.snapshot_strains[next_snapshot_]) {
    opt_.on_snapshot(sim_.snapshot(fmt::format("strain_{:.6g}", opt_.snapshot_strains[next_snapshot_])));
    ++next_snapshot_;
  }
}

// The generic stop criteria around the protocol's rule: unstable (non-finite state, runaway
// energy), the protocol's stop, max_time, max_steps, the wall-time limit.
bool RunLoop::stopped(const Reading& now) {
  const std::int64_t n = sim_.steps();
  if (n % 64 == 0 && (!sim_.state_finite() || !std::isfinite(now.stress))) {
    status_ = "unstable";
    message_ = fmt::format("non-finite state at step {} (t = {:.4g} s)", n, sim_.time());
    return true;
  }
  // Runaway energy: the kinetic energy cannot exceed the work the loading put in (fracture only
  // releases stored energy); 1.5x leaves room for the energy ledger's discretisation.
  if (n % 64 == 0) {
    const double ke = sim_.kinetic_energy(), input = std::abs(sim_.energy().external_work);
    if (ke > 1.5 * input + 1e-6) {
      status_ = "unstable";
      message_ = fmt::format("runaway energy at step {} (t = {:.4g} s): kinetic {:.3g} J > 1.5 x "
                             "the loading's work {:.3g} J", n, sim_.time(), ke, input);
      return true;
    }
  }
  const StopDecision d = protocol_.stop(sim_, now, {peak_, sim_.broken_pairs()});
  if (d.stop) {
    status_ = d.status;
    message_ = d.message;
    return true;
  }
  const RunLimits& lim = scene_.limits;
  if (lim.max_time_s > 0 && sim_.time() >= lim.max_time_s) {
    status_ = "max_time";  // the run's duration, not a strength (a fit leaves it out)
    message_ = fmt::format("reached run.max_time = {} s", lim.max_time_s);
    return true;
  }
  if (n >= lim.max_steps) {
    status_ = "max_steps";
    message_ = fmt::format("reached run.max_steps = {}", lim.max_steps);
    return true;
  }
  if (lim.max_wall_s > 0 && n % 256 == 0 &&
      std::chrono::duration<double>(clock::now() - t0_).count() > lim.max_wall_s) {
    status_ = "timeout";
    message_ = fmt::format("exceeded output.max_wall_s = {} s", lim.max_wall_s);
    return true;
  }
  return false;
}

void RunLoop::step_until_stop() {
  while (true) {
    sim_.step();
    protocol_.after_step(sim_);
    const Reading now = protocol_.reading(sim_);
    track_peak(now);
    take_profiles(now);
    track_failure(now);
    if (sim_.steps() % every_ == 0) record_row();
    report_progress(now);
    take_snapshots(now);
    if (stopped(now)) break;
  }
  wall_ = std::chrono::duration<double>(clock::now() - t0_).count();
  record_row();
  if (!peak_snapshot_.label.empty()) opt_.on_snapshot(std::move(peak_snapshot_));
  if (opt_.on_snapshot) opt_.on_snapshot(sim_.snapshot("end"));
}

nlohmann::json RunLoop::outcomes() const {
  const auto& en = sim_.energy();
  const double ke = sim_.kinetic_energy();
  const double balance = ke + en.internal_work + en.damping_work - en.external_work;
  const double scale = std::max({std::abs(en.external_work), std::abs(en.internal_work), 1e-300});
  const bool unstable = status_ == "unstable";
  nlohmann::json o = {
      {"status", status_},
      {"stop_reason", message_},
      {"strength_Pa", unstable ? nlohmann::json(nullptr) : num(peak_)},
      {"strain_at_peak", unstable ? nlohmann::json(nullptr) : num(strain_at_peak_)},
      {"first_failure_stress_Pa", num(first_failure_)},
      {"first_failure_strain", num(first_failure_strain_)},
      {"broken_pairs", sim_.broken_pairs()},
      {"steps", sim_.steps()},
      {"simulated_time_s", sim_.time()},
      {"wall_s", wall_},
      {"element_steps_per_s", double(sim_.elements().size()) * double(sim_.steps()) / wall_},
      {"energy_balance_error", num(balance / scale)},
  };
  const nlohmann::json derived_o = protocol_.derived_outcomes(), protocol_o = protocol_.outcomes(sim_);
  for (const auto& [k, v] : derived_o.items()) o[k] = v;
  for (const auto& [k, v] : protocol_o.items()) o[k] = v;
  return o;
}

// The fluid's outcomes; an "ok" whose pore pressures were not solved becomes fluid_unconverged.
void RunLoop::add_fluid_outcomes(RunResult& res) {
  const auto& fl = sim_.fluid_ledger();
  const double mass = sim_.total_fluid_mass();
  auto& o = res.outcomes;
  o["peak_pore_pressure_centre_Pa"] = num(peak_probe_pressure_);
  o["pore_pressure_centre_at_peak_Pa"] = num(probe_pressure_at_peak_);
  o["fluid_mass_change_kg"] = mass - mass0_;
  o["fluid_reservoir_inflow_kg"] = fl.reservoir_inflow_kg;
  o["fluid_mass_balance_error"] = num((mass - mass0_ - fl.reservoir_inflow_kg) / std::max(mass0_, 1e-300));
  o["desaturated_elements"] = fl.floored_elements;
  o["desaturation_element_steps"] = fl.ever_floored;
  const bool floored = fl.first_floor_time_s >= 0;
  o["first_desaturation_time_s"] = floored ? nlohmann::json(fl.first_floor_time_s) : nlohmann::json(nullptr);
  o["first_desaturation_x_m"] = floored ? nlohmann::json(fl.first_floor_x_m) : nlohmann::json(nullptr);
  o["first_desaturation_y_m"] = floored ? nlohmann::json(fl.first_floor_y_m) : nlohmann::json(nullptr);
  o["implicit_filtration_iterations"] = fl.implicit_iterations;
  o["implicit_filtration_factorizations"] = fl.implicit_factorizations;
  o["filtration_max_substeps"] = fl.max_substeps;
  o["filtration_implicit_fallback_steps"] = fl.implicit_fallback_steps;
  // events that must not pass unnoticed: counted and reported with the outcomes
  o["filtration_unconverged_steps"] = fl.implicit_unconverged_steps;
  o["pressure_no_root_element_steps"] = fl.pressure_no_root;
  // a run that ended with numbers (class finished or not_fitted) must have trustworthy ones: a run
  // whose pore pressures were not solved ends as a named failure (fits select status ok), its
  // numbers kept for inspection
  const auto cls = status_class(status_);
  if (cls && *cls != StatusClass::failed && (fl.implicit_unconverged_steps > 0 || fl.pressure_no_root > 0)) {
    status_ = res.status = "fluid_unconverged";
    message_ = res.message = fmt::format(
        "{} implicit filtration solves missed their tolerance and {} element pressure updates "
        "had no root: the pore pressures are not trustworthy",
        fl.implicit_unconverged_steps, fl.pressure_no_root);
    o["status"] = status_;
    o["stop_reason"] = message_;
  }
}

void RunLoop::write_files(const RunResult& res) const {
  if (opt_.out_dir.empty()) return;
  std::filesystem::create_directories(opt_.out_dir);
  write_series_csv(opt_.out_dir / "series.csv", res.series);
  write_profiles_csv(opt_.out_dir / "profiles.csv", res.profiles, protocol_spec(scene_.kind));
  // the summary last, written whole under a temporary name and renamed: a summary.json beside
  // the other files is always this run's, complete
  const auto summary = opt_.out_dir / "summary.json", tmp = opt_.out_dir / "summary.json.tmp";
  {
    std::ofstream f(tmp);
    f << res.summary.dump(2) << "\n";
    f.close();
    if (!f) throw std::runtime_error("cannot write " + tmp.string());
  }
  std::filesystem::rename(tmp, summary);
}

RunResult RunLoop::finish() {
  RunResult res;
  res.status = status_;
  res.message = message_;
  res.outcomes = outcomes();
  if (fluid_) add_fluid_outcomes(res);
  res.summary = {{"run_id", run_id(scene_)},
                 {"scene", scene_.resolved},
                 {"derived", derived_},
                 {"outcomes", res.outcomes},
                 {"validity", to_json(validity_flags(scene_.resolved))},
                 {"provenance", provenance()}};
  if (!at_peak_.x.empty()) profiles_.push_back(at_peak_);
  for (ProbeProfile& p : protocol_.own_profiles()) profiles_.push_back(std::move(p));
  res.profiles = profiles_;
  res.series = std::move(series_);
  write_files(res);
  return res;
}

}  // namespace

RunResult run_scene(const Scene& scene, const RunOptions& opt) {
  RunLoop run(scene, opt);
  run.print_stages();
  run.step_until_stop();
  return run.finish();
}

}  // namespace hca
