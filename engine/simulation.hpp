#pragma once
// One sample of the 2D movable-cellular-automata solid: its columns, the stages of a time step
// decided at set-up, the loading, and the diagnostics a run reads.
//
// Contract:
//   * the constructor takes a resolved Scene (validated at the edge) and builds the lattice,
//     materials, pair constants, dt (from the P-wave speed) and the stage list; nothing in step()
//     allocates, looks up strings or calls virtual functions;
//   * step() advances one dt; stages are public so tests can drive them one by one;
//   * all stresses are tension positive (Pa), per unit thickness in 2D.
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/boundary.hpp"
#include "engine/laws/drucker_prager.hpp"
#include "engine/laws/nikolaevskiy.hpp"
#include "engine/laws/plane_closure.hpp"
#include "engine/laws/pore_fluid.hpp"
#include "engine/lattice.hpp"
#include "engine/material.hpp"
#include "engine/protocol.hpp"
#include "engine/scene.hpp"
#include "engine/snapshot.hpp"
#include "engine/state.hpp"

namespace hca {

// Which stages a step calls, decided once at set-up (absent physics is absent).
struct StageList {
  bool boundary_groups = true; // driven boundary groups (the protocol's platens or surfaces)
  bool plasticity = false;    // any material with plasticity = true
  bool fracture = false;      // any breakable pair
  bool pair_damping = false;  // numerics.damping = pair_viscous
  bool local_damping = false; // numerics.damping = local
  bool plane_strain = false;  // sigma_zz tracked
  bool mechanics = true;      // false: rigid skeleton (fluid.skeleton = "rigid")
  bool fluid = false;         // a [fluid] table: pore pressure coupled to the stresses
  bool filtration = false;    // fluid and k > 0 (k = 0: undrained, no transfer stage)
  bool implicit_filtration = false;
  bool drained_limit = false;  // fluid.drained_limit_ratio: every pressure held, no filtration
  bool uniform_pairs = false; // every pair has the same constants (one material, equal sizes):
                              // the pair loops read them once instead of per pair
  bool uniform_materials = false;  // one material: the element loops read its laws once
  int filtration_substeps = 0;
  std::vector<std::string> names() const;
};

// Running sums of the energy balance (J per m of thickness).
// Fluid bookkeeping of a run.
struct FluidLedger {
  double reservoir_inflow_kg = 0;  // mass that entered from drained faces (negative: drained out)
  std::int64_t floored_elements = 0;  // elements whose pressure reached the P >= 0 floor (now)
  std::int64_t ever_floored = 0;      // element-steps at the floor so far
  double first_floor_time_s = -1;     // when and where the floor (P >= 0, pores >= 1e-3 V)
  double first_floor_x_m = 0, first_floor_y_m = 0;  // was first reached
  std::int64_t implicit_iterations = 0;
  std::int64_t implicit_factorizations = 0;  // Cholesky factorizations of the implicit preconditioner
  std::int64_t max_substeps = 0;      // explicit filtration: most sub-steps one step needed
  std::int64_t implicit_fallback_steps = 0;  // steps that needed > 8x the set-up sub-steps
  std::int64_t implicit_unconverged_steps = 0;  // implicit solves that missed their tolerance
  std::int64_t pressure_no_root = 0;  // element updates whose pressure equation had no root
};

// Most explicit filtration sub-steps per mechanical step; beyond it the scheme is refused (use
// the implicit one).
inline constexpr int kMaxExplicitSubsteps = 10000;

struct EnergyLedger {
  double internal_work = 0;  // work of pair forces on relative displacements (stored energy)
  double external_work = 0;  // work of the boundary drives, x and y
  double damping_work = 0;   // dissipated by damping (positive)
};

// Set-up choices that are not physics (tests use them to compare the two kernel paths).
struct SimOptions {
  bool uniform_fast_path = true;  // false: per-element and per-pair constants even if uniform
  bool reuse_factorization = true;  // false: the implicit filtration's CG with a Jacobi preconditioner
};

// The laws of one material, built once at set-up; element loops read them through the element's
// material index (or once per loop when the scene has one material).
struct ElementLaws {
  law::PlaneStrainClosure strain_closure;
  law::PlaneStressClosure stress_closure;
  double many_body_c;           // c = 1 - 2G/(3K)
  law::PoreFluidElement pore;   // fluid scenes only (zeros when dry)
  law::Nikolaevskiy plastic;
  law::DruckerPrager fracture;
  double pore_pressure_factor;  // b
  double biot_a;                // a
};

class Simulation {
 public:
  explicit Simulation(const Scene& scene, SimOptions options = {});
  Simulation(const Scene& scene, Lattice lattice, SimOptions options = {});
  // With a protocol of the caller's (tests: layouts no scene kind has).
  Simulation(const Scene& scene, std::unique_ptr<Protocol> protocol, SimOptions options = {});

  void step();

  // --- stages of a step, in order (model.md 6.7) ---
  void kick_drift();       // leapfrog: v += F/m dt, x += v dt; boundary groups driven
  void pair_increments();  // d_r/r, d_l/r of each pair; least-squares sums per element
  void element_strain();   // tr(d eps) by least squares -> d sigma_mean (Hooke, plane closure)
  void pair_stress();      // many-body pair law, contact limits of unlinked pairs; Love sums
  void love_stress();      // element stress tensors, boundary reactions included
  void plasticity();       // radial return per element, Newton-3 averaging per pair
  void fracture();         // Drucker-Prager per linked pair
  void pair_forces();      // geometry at the new positions; forces, torques, pair damping
  void filtration();       // fluid mass transfer between neighbours and to drained faces

  // --- boundary groups (engine/boundary.hpp), set up by the protocol ---
  std::size_t add_group(BoundaryGroup group);  // returns its index; marks its elements
  BoundaryGroup& group(const std::string& name);  // throws std::out_of_range if absent
  const std::vector<BoundaryGroup>& groups() const { return groups_; }
  std::vector<BoundaryGroup>& groups() { return groups_; }

  // --- fluid boundaries ---
  // Holds the elements' pore pressure at P from now on (a reservoir: they exchange whatever mass
  // that takes; the ledger counts it). Fluid scenes only. The stresses do not see a jump of the
  // held pressure (the Biot coupling is incremental): hold the current pressure, or use it on a
  // rigid skeleton.
  void hold_pressure(const std::vector<std::uint32_t>& elements, double P_Pa);

  // --- access ---
  Elements& elements() { return e_; }
  const Elements& elements() const { return e_; }
  Pairs& pairs() { return p_; }
  const Pairs& pairs() const { return p_; }
  const Lattice& lattice() const { return lattice_; }
  const StageList& stages() const { return stages_; }
  const Scene& scene() const { return scene_; }
  const std::vector<Material>& materials() const { return materials_; }
  const Material& material_of(std::size_t element) const { return materials_[e_.material[element]]; }
  Protocol& protocol() { return *protocol_; }
  const Protocol& protocol() const { return *protocol_; }
  double dt() const { return dt_; }
  double time() const { return time_; }
  std::int64_t steps() const { return steps_; }

  // --- diagnostics ---
  double p_wave_speed() const { return c_p_; }  // of the stiffest material (m/s)
  double kinetic_energy() const;
  const EnergyLedger& energy() const { return energy_; }
  std::int64_t broken_pairs() const { return broken_; }
  bool state_finite() const;
  const FluidLedger& fluid_ledger() const { return fluid_; }
  double total_fluid_mass() const;
  std::uint32_t centre_element() const { return protocol_->probe_element(); }
  nlohmann::json derived() const;        // dt, sizes, stages, wave speed, ...
  // The element columns by name (what sweep/fields writes; absent physics absent).
  FieldSnapshot snapshot(const std::string& label) const;

 private:
  void setup(Lattice lattice, std::unique_ptr<Protocol> protocol = nullptr);
  template <bool Uniform>
  void kick_drift_impl();
  template <bool PlaneStrain, bool Fluid, bool Uniform>
  void element_strain_impl();
  template <bool Uniform>
  void plasticity_impl();
  template <bool Uniform>
  void fracture_impl();
  template <bool Uniform>
  void pair_stress_impl();
  template <bool Uniform, bool Periodic>
  void pair_forces_impl();
  void setup_fluid();
  law::PoreFluidElement pore_fluid_law(const Material& m) const;
  const ElementLaws& laws_of(std::size_t element) const { return laws_[e_.material[element]]; }
  void filtration_explicit(int substeps);
  void setup_implicit();
  void filtration_implicit();
  void hold_reservoirs();
  double element_dt_bound(std::size_t i, double rho) const;
  double explicit_bound() const;
  double pack_filtration_lanes();
  double pair_biot_pressure(std::uint32_t i, std::uint32_t j) const;

  Scene scene_;
  SimOptions options_;
  Lattice lattice_;
  std::unique_ptr<Protocol> protocol_;
  std::vector<Material> materials_;
  std::vector<ElementLaws> laws_;  // per material
  std::vector<BoundaryGroup> groups_;
  struct GroupStep {  // a group's drive in this step, and its sums over its elements
    double vx, vy, fx_each, fy_each, rx, ry, sum_vx, sum_vy;
  };
  std::vector<GroupStep> group_step_;  // one per group (no allocation in the step)
  Elements e_;
  Pairs p_;
  FiltrationLanes lanes_;
  StageList stages_;
  std::vector<std::uint32_t> plastic_elements_, plastic_pairs_;
  // min sigma_c of the breakable pairs (set-up; infinite without any)
  double weakest_breakable_strength_Pa_ = std::numeric_limits<double>::infinity();
  bool periodic_pairs_ = false;  // some pair sees a periodic image (Pairs::shift_x present)
  double dt_ = 0, time_ = 0, c_p_ = 0;
  std::int64_t steps_ = 0, broken_ = 0;
  EnergyLedger energy_;
  FluidLedger fluid_;
  std::vector<std::uint32_t> boundary_elements_, reservoir_elements_;
  double fluid_dt_bound_ = 0;
  // the run's own time scales (set-up): filtration over the longest drainage path, and loading to
  // the solid's failure strain sigma_c / E at the nominal rate
  double filtration_time_s_ = 0, loading_time_s_ = 0;
  double filtration_time_s() const;
  double filtration_time_ratio() const;
  std::vector<double> conductance_sum_;
  struct PairConstants {
    double stiffness, mb_i, mb_j, love_weight, area, damping;
  } uniform_{};  // the constants of every pair when stages_.uniform_pairs
  struct ImplicitFiltration;  // Eigen's sparse solver state (engine/filtration.cpp)
  std::shared_ptr<ImplicitFiltration> implicit_;
};

}  // namespace hca
