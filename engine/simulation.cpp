// Set-up of a sample (columns, pair constants, dt, stage list), the time step, diagnostics.
#include "engine/simulation.hpp"

#include <cassert>
#include <cmath>
#include <numbers>
#include <random>
#include <algorithm>

#include "engine/laws/pair_elastic.hpp"

namespace hca {

std::vector<std::string> StageList::names() const {
  std::vector<std::string> s;
  if (mechanics) {
    s.push_back("kick_drift");
    if (platens) s.push_back("platen_rows");
    if (local_damping) s.push_back("local_damping");
    s.push_back("pair_increments");
    std::string es = plane_strain ? "element_strain(plane_strain" : "element_strain(plane_stress";
    s.push_back(es + (fluid ? "+pore_pressure)" : ")"));
    s.push_back("pair_stress");
    s.push_back("love_stress");
    if (plasticity) s.push_back("plasticity");
    if (fracture) s.push_back(fluid ? "fracture(effective)" : "fracture");
    s.push_back(pair_damping ? "pair_forces+pair_damping" : "pair_forces");
  }
  if (filtration)
    s.push_back(implicit_filtration
                    ? "filtration(implicit)"
                    : "filtration(explicit x" + std::to_string(filtration_substeps) + ")");
  else if (fluid)
    s.push_back("no_filtration(undrained)");
  return s;
}

Simulation::Simulation(const Scene& scene)
    : scene_(scene) {
  setup(make_hex_lattice(scene.width_m, scene.height_m, scene.element_size_m, scene.periodic_x));
}

Simulation::Simulation(const Scene& scene, Lattice lattice) : scene_(scene) {
  setup(std::move(lattice));
}

void Simulation::setup(Lattice lattice) {
  lattice_ = std::move(lattice);
  materials_ = {scene_.solid};
  const std::size_t N = lattice_.size(), P = lattice_.pairs.size();
  const double d = lattice_.d;
  const double volume = std::sqrt(3.0) / 2 * d * d;  // hexagonal cell x 1 m
  const double d_eq2 = 2 * std::sqrt(3.0) / std::numbers::pi * d * d;  // equivalent disk

  stages_.plane_strain = scene_.plane == Plane::strain;
  stages_.fluid = scene_.fluid.has_value();
  stages_.mechanics = !(stages_.fluid && scene_.fluid->rigid_skeleton);
  stages_.pair_damping = scene_.numerics.damping == Damping::pair_viscous;
  stages_.local_damping = scene_.numerics.damping == Damping::local;

  auto zeros = [](std::size_t n) { return std::vector<double>(n, 0.0); };
  e_.x = lattice_.x;
  e_.y = lattice_.y;
  e_.lsq.assign(N, LeastSquaresSums{});
  e_.force.assign(N, ForceSums{});
  e_.love.assign(N, LoveSums{});
  for (auto* c : {&e_.vx, &e_.vy, &e_.theta, &e_.omega, &e_.dsigma_mean,
                  &e_.sxx, &e_.syy, &e_.sxy, &e_.platen_fx, &e_.platen_fy, &e_.dp_stress})
    *c = zeros(N);
  if (stages_.plane_strain) e_.szz = zeros(N);
  e_.mass.assign(N, materials_[0].density_kg_m3 * volume);
  e_.volume.assign(N, volume);
  e_.inertia.resize(N);
  for (std::size_t i = 0; i < N; ++i) e_.inertia[i] = e_.mass[i] * d_eq2 / 8;
  e_.material.assign(N, 0);
  e_.role.assign(N, std::uint8_t(Role::interior));
  for (std::size_t i = 0; i < N; ++i) {
    if (lattice_.row[i] == 0) {
      e_.role[i] = std::uint8_t(Role::bottom_platen);
      bottom_row_.push_back(std::uint32_t(i));
    } else if (lattice_.row[i] == lattice_.rows - 1) {
      e_.role[i] = std::uint8_t(Role::top_platen);
      top_row_.push_back(std::uint32_t(i));
    } else if (lattice_.row[i] == lattice_.rows / 2) {
      mid_row_.push_back(std::uint32_t(i));
    }
  }
  platen_arm_ = std::sqrt(3.0) / 4 * d;

  // pairs and their constants
  std::mt19937_64 rng(scene_.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  p_.i.resize(P);
  p_.j.resize(P);
  p_.shift_x.resize(P);
  for (auto* c : {&p_.sigma, &p_.tau, &p_.nx, &p_.ny, &p_.r, &p_.dr_r, &p_.dl_r}) *c = zeros(P);
  p_.area.assign(P, d / std::sqrt(3.0));
  p_.love_weight.assign(P, (d / 2) * (d / std::sqrt(3.0)) / volume);
  p_.stiffness.resize(P);
  p_.mb_i.resize(P);
  p_.mb_j.resize(P);
  p_.strength.resize(P);
  p_.strength_ratio.resize(P);
  p_.friction.resize(P);
  p_.damping.assign(P, 0.0);
  p_.linked.assign(P, 1);
  p_.contact.assign(P, 1);
  p_.breakable.resize(P);
  for (std::size_t k = 0; k < P; ++k) {
    const auto& lp = lattice_.pairs[k];
    p_.i[k] = lp.i;
    p_.j[k] = lp.j;
    p_.shift_x[k] = lp.shift_x;
    const Material& mi = materials_[e_.material[lp.i]];
    const Material& mj = materials_[e_.material[lp.j]];
    const auto law = law::PairElastic::between(mi.shear_modulus_Pa, mj.shear_modulus_Pa);
    p_.stiffness[k] = law.k_Pa;
    p_.mb_i[k] = law.w_i;
    p_.mb_j[k] = law.w_j;
    const double sc = 0.5 * (mi.compressive_strength_Pa + mj.compressive_strength_Pa);
    const double scatter = 0.5 * (mi.strength_scatter + mj.strength_scatter);
    p_.strength[k] = scatter > 0 ? sc * std::max(0.1, 1 + scatter * normal(rng)) : sc;
    p_.strength_ratio[k] = 0.5 * (mi.strength_ratio + mj.strength_ratio);
    p_.friction[k] = 0.5 * (mi.contact_friction + mj.contact_friction);
    p_.breakable[k] = (mi.fracture && mj.fracture) ? 1 : 0;
    if (p_.breakable[k]) stages_.fracture = true;
    if (stages_.pair_damping) {
      // zeta x critical damping of the pair's normal spring: k_n = stiffness S / r
      const double kn = law.k_Pa * p_.area[k] / d;
      const double m_eff = e_.mass[lp.i] * e_.mass[lp.j] / (e_.mass[lp.i] + e_.mass[lp.j]);
      p_.damping[k] = scene_.numerics.damping_ratio * 2 * std::sqrt(kn * m_eff);
    }
  }
  // uniform pair constants: decided once, read once per loop instead of once per pair
  if (P > 0) {
    uniform_ = {p_.stiffness[0], p_.mb_i[0], p_.mb_j[0], p_.love_weight[0], p_.area[0],
                p_.damping[0]};
    stages_.uniform_pairs = true;
    for (std::size_t k = 0; k < P; ++k)
      if (p_.stiffness[k] != uniform_.stiffness || p_.mb_i[k] != uniform_.mb_i ||
          p_.mb_j[k] != uniform_.mb_j || p_.love_weight[k] != uniform_.love_weight ||
          p_.area[k] != uniform_.area || p_.damping[k] != uniform_.damping)
        stages_.uniform_pairs = false;
  }
  // plasticity: only elements of plastic materials, only their pairs
  for (std::size_t i = 0; i < N; ++i)
    if (materials_[e_.material[i]].plasticity) plastic_elements_.push_back(std::uint32_t(i));
  if (!plastic_elements_.empty()) {
    stages_.plasticity = true;
    e_.gamma_p = zeros(N);
    e_.theta_p = zeros(N);
    e_.ret_m.assign(N, 1.0);
    e_.ret_mean_tr = zeros(N);
    e_.ret_mean_fin = zeros(N);
    for (std::size_t k = 0; k < P; ++k)
      if (materials_[e_.material[p_.i[k]]].plasticity || materials_[e_.material[p_.j[k]]].plasticity)
        plastic_pairs_.push_back(std::uint32_t(k));
  }

  // time step from the P-wave speed of the stiffest material
  c_p_ = 0;
  for (const auto& m : materials_) c_p_ = std::max(c_p_, p_wave_speed(m, scene_.plane));
  dt_ = scene_.numerics.dt_safety * d / c_p_;

  // loading: smooth (sinusoidal) ramp to the final platen velocity (or traction), bottom fixed
  stages_.platens = stages_.mechanics;
  const double ramp = scene_.loading.ramp_time_s;
  auto smooth = [ramp](double t) {
    if (t >= ramp || ramp <= 0) return 1.0;
    return 0.5 * (1 - std::cos(std::numbers::pi * t / ramp));
  };
  if (scene_.loading.stress_controlled) {
    const double q = scene_.loading.target_stress_Pa * scene_.loading.sign;  // tension positive
    top_traction = [q, smooth](double t) { return q * smooth(t); };
  } else {
    const double V = platen_velocity_final() * scene_.loading.sign;
    top_velocity = [V, smooth](double t) { return V * smooth(t); };
  }
  bottom_velocity = [](double) { return 0.0; };
  centre_ = 0;
  {
    const double cx = 0.5 * lattice_.per_row * d, cy = 0.5 * (lattice_.rows - 1) * lattice_.row_spacing();
    double best = 1e300;
    for (std::size_t i = 0; i < N; ++i) {
      const double r2 = (lattice_.x[i] - cx) * (lattice_.x[i] - cx) + (lattice_.y[i] - cy) * (lattice_.y[i] - cy);
      if (r2 < best) { best = r2; centre_ = std::uint32_t(i); }
    }
  }
  std::sort(mid_row_.begin(), mid_row_.end(),
            [&](std::uint32_t a, std::uint32_t b) { return lattice_.x[a] < lattice_.x[b]; });
  if (stages_.fluid) setup_fluid();
  pair_forces();  // geometry of the initial state (forces are zero)
}

double Simulation::platen_velocity_final() const {
  return scene_.loading.strain_rate_1_s * lattice_.platen_distance();
}

void Simulation::step() {
  if (stages_.mechanics) {
    kick_drift();
    pair_increments();
    element_strain();
    pair_stress();
    love_stress();
    if (stages_.plasticity) plasticity();
    if (stages_.fracture) fracture();
    pair_forces();
  }
  if (stages_.filtration) filtration();
  time_ += dt_;
  ++steps_;
}

void Simulation::element_strain() {
  if (stages_.plane_strain) {
    if (stages_.fluid) element_strain_impl<true, true>();
    else element_strain_impl<true, false>();
  } else {
    if (stages_.fluid) element_strain_impl<false, true>();
    else element_strain_impl<false, false>();
  }
}

double Simulation::total_fluid_mass() const {
  double m = 0;
  for (double v : e_.fluid_mass) m += v;
  return m;
}

double Simulation::sigma_yy_platens() const {
  return (top_reaction_ - bottom_reaction_) / (2 * lattice_.load_width());
}

double Simulation::strain_yy() const {
  return (top_displacement_ - bottom_displacement_) / lattice_.platen_distance();
}

double Simulation::strain_xx_mid() const {
  if (mid_row_.size() < 2 || lattice_.periodic_x) return 0;
  std::uint32_t left = mid_row_.front(), right = mid_row_.front();
  for (auto i : mid_row_) {
    if (lattice_.x[i] < lattice_.x[left]) left = i;
    if (lattice_.x[i] > lattice_.x[right]) right = i;
  }
  const double L0 = lattice_.x[right] - lattice_.x[left];
  return (e_.x[right] - e_.x[left]) / L0 - 1;
}

double Simulation::kinetic_energy() const {
  double k = 0;
  for (std::size_t i = 0; i < e_.size(); ++i)
    k += 0.5 * e_.mass[i] * (e_.vx[i] * e_.vx[i] + e_.vy[i] * e_.vy[i]) +
         0.5 * e_.inertia[i] * e_.omega[i] * e_.omega[i];
  return k;
}

bool Simulation::state_finite() const {
  for (std::size_t i = 0; i < e_.size(); ++i)
    if (!std::isfinite(e_.x[i] + e_.y[i] + e_.vx[i] + e_.vy[i] + e_.omega[i] + e_.syy[i]))
      return false;
  for (double p : e_.pore_pressure)
    if (!std::isfinite(p)) return false;
  return std::isfinite(top_reaction_ + bottom_reaction_);
}

nlohmann::json Simulation::derived() const {
  nlohmann::json j;
  j["dt_s"] = dt_;
  j["dt_rule"] = "numerics.dt_safety * d / c_P";
  j["p_wave_speed_m_s"] = c_p_;
  j["elements"] = e_.size();
  j["pairs"] = p_.size();
  j["rows"] = lattice_.rows;
  j["elements_per_short_row"] = lattice_.per_row;
  j["platen_distance_m"] = lattice_.platen_distance();
  j["load_width_m"] = lattice_.load_width();
  j["platen_velocity_m_s"] = platen_velocity_final();
  j["ramp_time_s"] = scene_.loading.ramp_time_s;
  j["stages"] = stages_.names();
  j["shear_modulus_Pa"] = materials_[0].shear_modulus_Pa;
  j["poisson_ratio"] = materials_[0].poisson_ratio;
  j["biot_a"] = materials_[0].biot_a;
  j["pair_damping_N_s_m"] = p_.damping.empty() ? 0.0 : p_.damping[0];
  if (stages_.fluid) {
    j["fluid_feedback_gain"] = scene_.fluid->feedback_gain;
    j["filtration"] = !stages_.filtration ? "none (undrained)"
                      : stages_.implicit_filtration ? "implicit" : "explicit";
    j["filtration_substeps"] = stages_.filtration_substeps;
    j["filtration_dt_bound_s"] = fluid_dt_bound_;
    const auto& f = *scene_.fluid;
    const double k = materials_[0].permeability_m2;
    j["filtration_time_s"] =
        k > 0 ? nlohmann::json(materials_[0].porosity * f.viscosity_Pa_s * scene_.width_m *
                               scene_.width_m / (4 * f.bulk_modulus_Pa * k))
              : nlohmann::json(nullptr);
  }
  return j;
}

}  // namespace hca
