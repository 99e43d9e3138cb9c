// The uniaxial protocol: its keys, platen groups, readings, stop rule, series and outcomes.
#include "engine/protocols/uniaxial.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>

#include "engine/scene_reader.hpp"
#include "engine/simulation.hpp"
#include "hca/laws_common/c_solid.hpp"

namespace hca {

namespace {
constexpr const char* kKind = "uniaxial";
constexpr const char* kStrain = "axial_strain";  // the reading's names
// The mass-scaling guard: the Fig. 1 sample (W = 10 mm, H = 20 mm) at 25 1/s has 0.041; 10% above
// it (docs/model.md "Mass scaling": the peak at 50 1/s, 0.082, is 0.7% above the 25 1/s one, 25
// against 12.5 1/s 0.15%; the first failure is quasi-static up to 100 1/s).
constexpr double kQuasiStaticInertiaNumber = 0.045;
// The first failure: quasi-static up to 100 1/s for the Fig. 1 sample (0.1635: 65.371 against
// 65.393 MPa at 12.5 1/s, docs/model.md "Mass scaling"), the largest rate measured; 1% above it.
constexpr double kFirstFailureInertiaNumber = 0.165;
constexpr const char* kStress = "axial_stress_Pa";
}

ProtocolSpec UniaxialProtocol::spec() {
  return {kKind,
          "uniaxial compression or tension of a rectangular sample between platens (paper sec. 3)",
          Plane::stress,
          {FluidFace::drained, FluidFace::impermeable},
          {},  // its statuses are the run loop's
          kStrain,
          kStress,
          &add_keys,
          &resolve_sample,
          &solid_defaults,
          "stress",
          kQuasiStaticInertiaNumber,
          kFirstFailureInertiaNumber,
          [](const nlohmann::json& r) { return r.value("loading.mode", std::string("velocity")) == "velocity"; },
          &resolve,
          [](const nlohmann::json&) { return nlohmann::json::object(); },
          nullptr,  // the rectangle
          &make};
}

const char* UniaxialProtocol::kind() const { return kKind; }

const UniaxialParams& UniaxialParams::of(const Scene& scene) {
  assert(scene.kind == kKind && scene.protocol_params);
  return static_cast<const UniaxialParams&>(*scene.protocol_params);
}

void UniaxialProtocol::add_keys(std::vector<ParamSpec>& v) {
  using namespace keys;
  v.push_back(text("loading.mode", {"velocity", "stress", "force"},
                   "velocity-controlled platen, a traction on the top row, or a rigid platen under a "
                   "servo-controlled force (stress and force: ramp, then hold)"));
  v.push_back(positive("loading.target_stress", "Pa",
                       "stress and force modes: the stress to reach and hold"));
  v.push_back(text("loading.direction", {"compression", "tension"}, "sense of the platen motion"));
  v.push_back(text("loading.platen", {"frictionless", "bonded"},
                   "platen rows free in x (frictionless) or held in x (bonded)"));
}

void UniaxialProtocol::resolve_sample(SceneReader& g, Scene& s) {
  s.width_m = g.real("sample.width", 0.01);
  s.height_m = g.real("sample.height", 2 * s.width_m);
  s.element_size_m = g.real("sample.element_size", s.width_m / 40);
  s.periodic_x = g.boolean("sample.periodic_x", false);
}

void UniaxialProtocol::resolve(SceneReader& g, Scene& s) {
  auto params = std::make_shared<UniaxialParams>();
  UniaxialParams& u = *params;
  const std::string mode = g.text("loading.mode", "velocity");
  u.mode = mode == "stress"  ? LoadingMode::stress
           : mode == "force" ? LoadingMode::force
                             : LoadingMode::velocity;
  s.loading.rate_driven = u.mode == LoadingMode::velocity;
  if (u.mode != LoadingMode::velocity) {
    if (!g.given("loading.target_stress"))
      throw InputError(g.where("loading.mode"), "loading.target_stress", "",
                       fmt::format("loading.mode = \"{}\" needs the stress to hold", mode),
                       "a number > 0 Pa");
    u.target_stress_Pa = g.real("loading.target_stress", 0);
    if (!(g.given("run.max_time") && std::get<double>(g.set.find("run.max_time")->value) > 0))
      throw InputError(g.where("loading.mode"), "run.max_time", "",
                       fmt::format("a {}-controlled run needs its duration", mode),
                       "a number > 0 s");
  }
  s.loading.strain_rate_1_s = g.real("loading.strain_rate", 1.0);
  u.sign = g.text("loading.direction", "compression") == "compression" ? -1 : +1;
  // Platen rows follow the platen in y in both senses (they pull in tension); "bonded" also holds
  // them in x.
  u.bonded_platens = g.text("loading.platen", "frictionless") == "bonded";
  s.protocol_params = std::move(params);
  const double cp = p_wave_speed(s.solid, s.plane);
  const double scale = mass_scale(s.numerics.inertia_strain_rate_1_s, s.loading.strain_rate_1_s);
  s.loading.ramp_time_s = g.real("loading.ramp_time", 5 * s.height_m / cp * std::sqrt(scale));
}

std::unique_ptr<Protocol> UniaxialProtocol::make(const Scene& scene) {
  return std::make_unique<UniaxialProtocol>(scene);
}

double UniaxialProtocol::platen_velocity_final(const Simulation& sim) const {
  return scene_.loading.strain_rate_1_s * sim.lattice().platen_distance();
}

void UniaxialProtocol::setup(Simulation& sim) {
  const Lattice& L = sim.lattice();
  const Loading& ld = scene_.loading;
  const UniaxialParams& u = params_;
  BoundaryGroup top, bottom;
  top.name = "top";
  bottom.name = "bottom";
  for (std::size_t i = 0; i < L.size(); ++i) {
    if (L.row[i] == 0) bottom.elements.push_back(std::uint32_t(i));
    else if (L.row[i] == L.rows - 1) top.elements.push_back(std::uint32_t(i));
    else if (L.row[i] == L.rows / 2) mid_row_.push_back(std::uint32_t(i));
  }
  std::sort(mid_row_.begin(), mid_row_.end(),
            [&](std::uint32_t a, std::uint32_t b) { return L.x[a] < L.x[b]; });
  top.load_width_m = bottom.load_width_m = L.load_width();
  top.love_arm_m = std::sqrt(3.0) / 4 * L.d;
  bottom.love_arm_m = -top.love_arm_m;

  // smooth (sinusoidal) ramp to the final platen velocity, traction or force; bottom fixed
  const SmoothRamp smooth{0, ld.ramp_time_s};
  const AxisDrive x_drive = u.bonded_platens ? AxisDrive::velocity([](double) { return 0.0; })
                                             : AxisDrive::free_motion();
  const double q = u.target_stress_Pa * u.sign;  // tension positive
  switch (u.mode) {
    case LoadingMode::velocity: {
      const double V = platen_velocity_final(sim) * u.sign;
      top.y = AxisDrive::velocity([V, smooth](double t) { return V * smooth(t); });
      top.x = x_drive;
      break;
    }
    case LoadingMode::stress:
      top.y = AxisDrive::traction([q, smooth](double t) { return q * smooth(t); });
      break;
    case LoadingMode::force:
      top.y = AxisDrive::servo([q, smooth](double t) { return q * smooth(t); });
      top.x = x_drive;
      top.servo_gain_m_s_N =
          1 / (scene_.solid.density_kg_m3 * scene_.numerics.mass_scale * sim.p_wave_speed() *
               top.load_width_m);
      break;
  }
  bottom.y = AxisDrive::velocity([](double) { return 0.0; });
  bottom.x = x_drive;
  top_ = sim.add_group(std::move(top));
  bottom_ = sim.add_group(std::move(bottom));

  const double cx = 0.5 * L.per_row * L.d, cy = 0.5 * (L.rows - 1) * L.row_spacing();
  double best = 1e300;
  for (std::size_t i = 0; i < L.size(); ++i) {
    const double r2 = (L.x[i] - cx) * (L.x[i] - cx) + (L.y[i] - cy) * (L.y[i] - cy);
    if (r2 < best) {
      best = r2;
      centre_ = std::uint32_t(i);
    }
  }
}

double UniaxialProtocol::strain_yy(const Simulation& sim) const {
  const auto& g = sim.groups();
  return (g[top_].displacement_y_m - g[bottom_].displacement_y_m) / sim.lattice().platen_distance();
}

double UniaxialProtocol::sigma_yy(const Simulation& sim) const {
  const auto& g = sim.groups();
  return (g[top_].reaction_y_N - g[bottom_].reaction_y_N) / (2 * sim.lattice().load_width());
}

double UniaxialProtocol::strain_xx_mid(const Simulation& sim) const {
  if (mid_row_.size() < 2 || sim.lattice().periodic_x) return 0;
  const auto& L = sim.lattice();
  const auto& e = sim.elements();
  std::uint32_t left = mid_row_.front(), right = mid_row_.front();
  for (auto i : mid_row_) {
    if (L.x[i] < L.x[left]) left = i;
    if (L.x[i] > L.x[right]) right = i;
  }
  const double L0 = L.x[right] - L.x[left];
  return (e.x[right] - e.x[left]) / L0 - 1;
}

Reading UniaxialProtocol::reading(const Simulation& sim) const {
  const double sign = params_.sign;
  return {sign * strain_yy(sim), sign * sigma_yy(sim)};
}

std::vector<SeriesColumn> UniaxialProtocol::series_columns(const Simulation& sim) const {
  std::vector<SeriesColumn> c = {
      {kStrain, [this](const Simulation& s) { return reading(s).strain; }},
      {kStress, [this](const Simulation& s) { return reading(s).stress; }},
      {"lateral_strain", [this](const Simulation& s) { return strain_xx_mid(s); }},
  };
  for (auto& col : common_series_columns()) c.push_back(std::move(col));
  const std::size_t top = top_;
  const double sign = params_.sign;
  c.push_back({"platen_displacement_m", [top, sign](const Simulation& s) {
                 return sign * s.groups()[top].displacement_y_m;
               }});
  if (sim.stages().fluid) {
    const std::uint32_t centre = centre_;
    c.push_back({"pore_pressure_centre_Pa",
                 [centre](const Simulation& s) { return s.elements().pore_pressure[centre]; }});
  }
  return c;
}

std::int64_t UniaxialProtocol::steps_guess(const Simulation& sim) const {
  const double peak_strain_guess =
      1.5 * scene_.solid.compressive_strength_Pa / scene_.solid.young_modulus_Pa;
  return std::int64_t(scene_.loading.ramp_time_s / sim.dt() +
                      peak_strain_guess / (scene_.loading.strain_rate_1_s * sim.dt()));
}

StopDecision UniaxialProtocol::stop(const Simulation&, const Reading& now,
                                    const RunProgress& pr) const {
  const auto& lim = scene_.limits;
  if (pr.broken_pairs > 0 && now.stress < lim.stop_drop_fraction * pr.peak_stress)
    return {true, "ok", fmt::format("stress fell below {} of its peak", lim.stop_drop_fraction)};
  if (now.strain >= lim.max_strain)
    return {true, "max_strain", fmt::format("reached run.max_strain = {}", lim.max_strain)};
  return {};
}

// Outcomes derived from the parameters alone (parameters.md "Derived quantities").
nlohmann::json UniaxialProtocol::derived_outcomes() const {
  nlohmann::json o = nlohmann::json::object();
  if (!scene_.fluid) return o;
  const Material& m = scene_.solid;
  const FluidParams& f = *scene_.fluid;
  const double k = m.permeability_m2, W = scene_.width_m, phi = m.porosity;
  const double A = k > 0 ? scene_.loading.strain_rate_1_s * f.viscosity_Pa_s * phi * W * W / (4 * k)
                         : INFINITY;
  o["a_fluid_Pa"] = std::isfinite(A) ? nlohmann::json(A) : nlohmann::json(nullptr);
  // eq. 12, both readings of model.md sec. 8 (docs/model.md: the modulus convention)
  const double E = m.young_modulus_Pa, a = m.biot_a, b = m.pore_pressure_factor,
               sc = m.compressive_strength_Pa, Kb = m.bulk_modulus_Pa;
  const double c_main = law::CSolid::main(E, a, phi, Kb, b, sc);
  const double c_alt = law::CSolid::alternative(E, a, phi, Kb, b, sc);
  o["c_solid_main_inv_sqrt_Pa"] = c_main;
  o["c_solid_alt_inv_sqrt_Pa"] = c_alt;
  o["a_fluid_c_solid_main"] = std::isfinite(A) ? nlohmann::json(A * c_main) : nlohmann::json(nullptr);
  o["a_fluid_c_solid_alt"] = std::isfinite(A) ? nlohmann::json(A * c_alt) : nlohmann::json(nullptr);
  // eq. 11 in true moduli (verification.md sec. 4)
  const double lam = m.strength_ratio, Ks = m.grain_bulk_modulus_Pa, K = m.bulk_modulus_Pa;
  o["sigma_min_eq11_Pa"] =
      sc / (1 + 0.5 * (lam - 1) * (b * f.bulk_modulus_Pa / phi) * (1 / K - 1 / Ks));
  return o;
}

nlohmann::json UniaxialProtocol::derived(const Simulation& sim) const {
  const Lattice& L = sim.lattice();
  nlohmann::json j;
  j["rows"] = L.rows;
  j["elements_per_short_row"] = L.per_row;
  j["platen_distance_m"] = L.platen_distance();
  j["load_width_m"] = L.load_width();
  j["platen_velocity_m_s"] = platen_velocity_final(sim);
  j["ramp_time_s"] = scene_.loading.ramp_time_s;
  return j;
}

void UniaxialProtocol::take_profile(const Simulation& sim, ProbeProfile& p) const {
  const auto& e = sim.elements();
  p.coordinate = "x_m";
  p.strain_name = kStrain;
  p.stress_name = kStress;
  p.x.resize(mid_row_.size());
  p.pressure.resize(mid_row_.size());
  p.mean.resize(mid_row_.size());
  const bool szz = !e.szz.empty(), fluid = !e.pore_pressure.empty();
  for (std::size_t k = 0; k < mid_row_.size(); ++k) {
    const auto i = mid_row_[k];
    p.x[k] = e.x[i];
    p.pressure[k] = fluid ? e.pore_pressure[i] : 0.0;
    p.mean[k] = (e.sxx[i] + e.syy[i] + (szz ? e.szz[i] : 0.0)) / 3;
  }
}

}  // namespace hca
