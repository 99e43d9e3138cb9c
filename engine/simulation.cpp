// Set-up of a sample (columns, pair constants, dt, stage list), the time step, diagnostics.
#include "engine/simulation.hpp"

#include <cassert>
#include <cmath>
#include <numbers>
#include <random>
#include <algorithm>

#include "engine/laws/coulomb_contact.hpp"
#include "engine/laws/pair_elastic.hpp"

namespace hca {

std::vector<std::string> StageList::names() const {
  std::vector<std::string> s;
  if (mechanics) {
    s.push_back("kick_drift");
    if (boundary_groups) s.push_back("boundary_groups");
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
  if (drained_limit)
    s.push_back("drained_limit(no_filtration)");
  else if (filtration)
    s.push_back(implicit_filtration
                    ? "filtration(implicit)"
                    : "filtration(explicit x" + std::to_string(filtration_substeps) + ")");
  else if (fluid)
    s.push_back("no_filtration(undrained)");
  return s;
}

Simulation::Simulation(const Scene& scene, SimOptions options)
    : scene_(scene), options_(options) {
  setup(sample_lattice(scene));
}

Simulation::Simulation(const Scene& scene, Lattice lattice, SimOptions options)
    : scene_(scene), options_(options) {
  setup(std::move(lattice));
}

Simulation::Simulation(const Scene& scene, std::unique_ptr<Protocol> protocol, SimOptions options)
    : scene_(scene), options_(options) {
  setup(sample_lattice(scene), std::move(protocol));
}

std::size_t Simulation::add_group(BoundaryGroup group) {
  assert(groups_.size() < kNoGroup);
  const auto g = std::uint8_t(groups_.size());
  for (const auto i : group.elements) {
    assert(e_.group[i] == kNoGroup);  // an element belongs to one group at most
    e_.group[i] = g;
  }
  groups_.push_back(std::move(group));
  group_step_.resize(groups_.size());
  return g;
}

BoundaryGroup& Simulation::group(const std::string& name) {
  for (auto& g : groups_)
    if (g.name == name) return g;
  throw std::out_of_range("no boundary group '" + name + "'");
}

void Simulation::setup(Lattice lattice, std::unique_ptr<Protocol> protocol) {
  lattice_ = std::move(lattice);
  protocol_ = protocol ? std::move(protocol) : protocol_spec(scene_.kind).make(scene_);
  materials_ = protocol_->materials();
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
  for (auto* c : {&e_.vx, &e_.vy, &e_.omega, &e_.dsigma_mean,
                  &e_.sxx, &e_.syy, &e_.sxy, &e_.boundary_fx, &e_.boundary_fy, &e_.dp_stress})
    *c = zeros(N);
  if (stages_.plane_strain) e_.szz = zeros(N);
  e_.material.resize(N);
  for (std::size_t i = 0; i < N; ++i) {
    e_.material[i] = protocol_->material_of(lattice_, i);
    assert(e_.material[i] < materials_.size());
  }
  e_.mass.resize(N);
  const double scale = scene_.numerics.mass_scale;  // 1 unless numerics.inertia_strain_rate
  for (std::size_t i = 0; i < N; ++i)
    e_.mass[i] = materials_[e_.material[i]].density_kg_m3 * scale * volume;
  e_.volume.assign(N, volume);
  e_.inertia.resize(N);
  for (std::size_t i = 0; i < N; ++i) e_.inertia[i] = e_.mass[i] * d_eq2 / 8;
  e_.group.assign(N, kNoGroup);
  for (const auto& m : materials_) {
    ElementLaws L{law::PlaneStrainClosure{m.bulk_modulus_Pa, m.many_body_c},
                  law::PlaneStressClosure{m.k_plane_stress_Pa}, m.many_body_c,
                  law::PoreFluidElement{},
                  law::Nikolaevskiy{m.shear_modulus_Pa, m.bulk_modulus_Pa, m.internal_friction,
                                    m.dilatancy, m.yield_stress_Pa, m.hardening_modulus_Pa},
                  law::DruckerPrager{m.strength_ratio}, m.pore_pressure_factor, m.biot_a};
    if (stages_.fluid) L.pore = pore_fluid_law(m);
    laws_.push_back(L);
  }
  stages_.uniform_materials = options_.uniform_fast_path && materials_.size() == 1;

  // pairs and their constants
  std::mt19937_64 rng(scene_.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  p_.i.resize(P);
  p_.j.resize(P);
  periodic_pairs_ = std::any_of(lattice_.pairs.begin(), lattice_.pairs.end(),
                               [](const auto& lp) { return lp.shift_x != 0; });
  if (periodic_pairs_) p_.shift_x.resize(P);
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
  p_.post_failure.resize(P);
  for (std::size_t k = 0; k < P; ++k) {
    const auto& lp = lattice_.pairs[k];
    p_.i[k] = lp.i;
    p_.j[k] = lp.j;
    if (periodic_pairs_) p_.shift_x[k] = lp.shift_x;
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
    p_.post_failure[k] = std::uint8_t(law::weaker(law::PostFailure(mi.post_failure),
                                                  law::PostFailure(mj.post_failure)));
    if (p_.breakable[k]) {
      weakest_breakable_strength_Pa_ = std::min(weakest_breakable_strength_Pa_, p_.strength[k]);
      stages_.fracture = true;
    }
    if (stages_.pair_damping) {
      // zeta x critical damping of the pair's normal spring: k_n = stiffness S / r
      const double kn = law.k_Pa * p_.area[k] / d;
      const double m_eff = e_.mass[lp.i] * e_.mass[lp.j] / (e_.mass[lp.i] + e_.mass[lp.j]);
      p_.damping[k] = scene_.numerics.damping_ratio * 2 * std::sqrt(kn * m_eff);
    }
  }
  // uniform pair constants: decided once, read once per loop instead of once per pair
  if (P > 0 && options_.uniform_fast_path) {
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
  for (const auto& m : materials_) c_p_ = std::max(c_p_, hca::p_wave_speed(m, scene_.plane));
  c_p_ /= std::sqrt(scale);  // the wave speed of the scaled inertia
  dt_ = scene_.numerics.dt_safety * d / c_p_;

  // the protocol's boundary groups, probe element and probe line
  stages_.boundary_groups = stages_.mechanics;
  protocol_->setup(*this);
  if (stages_.fluid) setup_fluid();
  pair_forces();  // geometry of the initial state (forces are zero)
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
  const bool u = stages_.uniform_materials;
  if (stages_.plane_strain) {
    if (stages_.fluid) u ? element_strain_impl<true, true, true>() : element_strain_impl<true, true, false>();
    else u ? element_strain_impl<true, false, true>() : element_strain_impl<true, false, false>();
  } else {
    if (stages_.fluid) u ? element_strain_impl<false, true, true>() : element_strain_impl<false, true, false>();
    else u ? element_strain_impl<false, false, true>() : element_strain_impl<false, false, false>();
  }
}

double Simulation::total_fluid_mass() const {
  double m = 0;
  for (double v : e_.fluid_mass) m += v;
  return m;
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
  for (const auto& g : groups_)
    if (!std::isfinite(g.reaction_x_N + g.reaction_y_N + g.displacement_x_m + g.displacement_y_m))
      return false;
  return true;
}

nlohmann::json Simulation::derived() const {
  nlohmann::json j = protocol_->derived(*this);
  j["scene_kind"] = protocol_->kind();
  j["dt_s"] = dt_;
  j["dt_rule"] = "numerics.dt_safety * d / c_P";
  j["p_wave_speed_m_s"] = c_p_;
  if (scene_.numerics.inertia_strain_rate_1_s > 0) j["mass_scale"] = scene_.numerics.mass_scale;
  j["elements"] = e_.size();
  j["pairs"] = p_.size();
  j["stages"] = stages_.names();
  // the first material is the scene's solid; every material is listed with its derived constants
  j["shear_modulus_Pa"] = scene_.solid.shear_modulus_Pa;
  j["poisson_ratio"] = scene_.solid.poisson_ratio;
  j["biot_a"] = scene_.solid.biot_a;
  if (materials_.size() > 1) {
    nlohmann::json ms = nlohmann::json::array();
    for (const auto& m : materials_)
      ms.push_back({{"shear_modulus_Pa", m.shear_modulus_Pa}, {"poisson_ratio", m.poisson_ratio},
                    {"biot_a", m.biot_a}, {"permeability_m2", m.permeability_m2},
                    {"plasticity", m.plasticity}, {"fracture", m.fracture}});
    j["materials"] = ms;
  }
  j["pair_damping_N_s_m"] = p_.damping.empty() ? 0.0 : p_.damping[0];
  nlohmann::json gs = nlohmann::json::array();
  for (const auto& g : groups_) {
    nlohmann::json gj = {{"name", g.name}, {"elements", g.elements.size()},
                         {"drive_x", g.x.name()}, {"drive_y", g.y.name()}};
    if (g.servo_gain_m_s_N > 0) {
      // loop gain G dt k of the servo, k = sqrt(3) G_s per element (engine/boundary.hpp)
      const double Gs = material_of(g.elements.front()).shear_modulus_Pa;
      gj["servo_gain_m_s_N"] = g.servo_gain_m_s_N;
      gj["servo_loop_gain"] =
          g.servo_gain_m_s_N * dt_ * std::sqrt(3.0) * Gs * double(g.elements.size());
    }
    gs.push_back(gj);
  }
  j["boundary_groups"] = gs;
  if (stages_.fluid) {
    j["fluid_feedback_gain"] = scene_.fluid->feedback_gain;
    j["filtration"] = stages_.drained_limit ? "none (drained limit)"
                      : !stages_.filtration ? "none (undrained)"
                      : stages_.implicit_filtration ? "implicit" : "explicit";
    if (filtration_time_s_ > 0) {
      j["filtration_time_s"] = filtration_time_s_;
      j["loading_time_s"] = loading_time_s_;
      j["filtration_time_ratio"] = filtration_time_ratio();
    }
    j["filtration_substeps"] = stages_.filtration_substeps;
    j["filtration_dt_bound_s"] = fluid_dt_bound_;
  }
  return j;
}

FieldSnapshot Simulation::snapshot(const std::string& label) const {
  FieldSnapshot s;
  s.label = label;
  s.time_s = time_;
  s.step = steps_;
  s.strain = protocol_->reading(*this).strain;
  s.count = e_.size();
  s.xy.resize(2 * s.count);
  for (std::size_t i = 0; i < s.count; ++i) {
    s.xy[2 * i] = e_.x[i];
    s.xy[2 * i + 1] = e_.y[i];
  }
  s.fields.emplace_back("radius", std::vector<double>(s.count, lattice_.d / 2));
  s.fields.emplace_back("vx", e_.vx);
  s.fields.emplace_back("vy", e_.vy);
  s.fields.emplace_back("sxx", e_.sxx);
  s.fields.emplace_back("syy", e_.syy);
  s.fields.emplace_back("sxy", e_.sxy);
  if (!e_.szz.empty()) s.fields.emplace_back("szz", e_.szz);
  if (!e_.pore_pressure.empty()) {
    s.fields.emplace_back("pore_pressure", e_.pore_pressure);
    s.fields.emplace_back("desaturated", std::vector<double>(e_.floored.begin(), e_.floored.end()));
  }
  if (materials_.size() > 1)
    s.fields.emplace_back("material", std::vector<double>(e_.material.begin(), e_.material.end()));
  if (!e_.gamma_p.empty()) s.fields.emplace_back("gamma_p", e_.gamma_p);
  std::vector<double> total(s.count, 0), broken(s.count, 0);
  for (std::size_t k = 0; k < p_.size(); ++k) {
    for (std::uint32_t el : {p_.i[k], p_.j[k]}) {
      total[el] += 1;
      if (!p_.linked[k]) broken[el] += 1;
    }
  }
  for (std::size_t i = 0; i < s.count; ++i) broken[i] = total[i] > 0 ? broken[i] / total[i] : 0;
  s.fields.emplace_back("damage", std::move(broken));
  return s;
}

}  // namespace hca
