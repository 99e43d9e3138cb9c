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
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/laws/pore_fluid.hpp"
#include "engine/lattice.hpp"
#include "engine/material.hpp"
#include "engine/scene.hpp"
#include "engine/state.hpp"

namespace hca {

// Which stages a step calls, decided once at set-up (absent physics is absent).
struct StageList {
  bool platens = true;        // prescribed platen rows (uniaxial loading)
  bool plasticity = false;    // any material with plasticity = true
  bool fracture = false;      // any breakable pair
  bool pair_damping = false;  // numerics.damping = pair_viscous
  bool local_damping = false; // numerics.damping = local
  bool plane_strain = false;  // sigma_zz tracked
  bool mechanics = true;      // false: rigid skeleton (fluid.skeleton = "rigid")
  bool fluid = false;         // a [fluid] table: pore pressure coupled to the stresses
  bool filtration = false;    // fluid and k > 0 (k = 0: undrained, no transfer stage)
  bool implicit_filtration = false;
  bool uniform_pairs = false; // every pair has the same constants (one material, equal sizes):
                              // the pair loops read them once instead of per pair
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
  std::int64_t max_substeps = 0;      // explicit filtration: most sub-steps one step needed
  std::int64_t implicit_fallback_steps = 0;  // steps that needed > 8x the set-up sub-steps
};

struct EnergyLedger {
  double internal_work = 0;  // work of pair forces on relative displacements (stored energy)
  double external_work = 0;  // work of the platens
  double damping_work = 0;   // dissipated by damping (positive)
};

class Simulation {
 public:
  explicit Simulation(const Scene& scene);
  Simulation(const Scene& scene, Lattice lattice);

  void step();

  // --- stages of a step, in order (model.md 6.7) ---
  void kick_drift();       // leapfrog: v += F/m dt, x += v dt; platen rows prescribed
  void pair_increments();  // d_r/r, d_l/r of each pair; least-squares sums per element
  void element_strain();   // tr(d eps) by least squares -> d sigma_mean (Hooke, plane closure)
  void pair_stress();      // many-body pair law, contact limits of unlinked pairs; Love sums
  void love_stress();      // element stress tensors, platen reactions included
  void plasticity();       // radial return per element, Newton-3 averaging per pair
  void fracture();         // Drucker-Prager per linked pair
  void pair_forces();      // geometry at the new positions; forces, torques, pair damping
  void filtration();       // fluid mass transfer between neighbours and to drained faces

  // --- loading ---
  // Prescribed y-velocity of the top and bottom platen rows as functions of time (empty: free).
  std::function<double(double)> top_velocity, bottom_velocity;
  // Stress mode: traction on the top row (tension positive, Pa) as a function of time.
  std::function<double(double)> top_traction;

  // --- access ---
  Elements& elements() { return e_; }
  const Elements& elements() const { return e_; }
  Pairs& pairs() { return p_; }
  const Pairs& pairs() const { return p_; }
  const Lattice& lattice() const { return lattice_; }
  const StageList& stages() const { return stages_; }
  const Scene& scene() const { return scene_; }
  const std::vector<Material>& materials() const { return materials_; }
  double dt() const { return dt_; }
  double time() const { return time_; }
  std::int64_t steps() const { return steps_; }

  // --- diagnostics ---
  double platen_velocity_final() const;  // |V| = strain_rate x L0 (m/s)
  double sigma_yy_platens() const;       // from the platen reactions, tension positive (Pa)
  double strain_yy() const;              // platen displacement / L0, tension positive
  double strain_xx_mid() const;          // mid-height row, from its end elements
  double kinetic_energy() const;
  const EnergyLedger& energy() const { return energy_; }
  std::int64_t broken_pairs() const { return broken_; }
  bool state_finite() const;
  const FluidLedger& fluid_ledger() const { return fluid_; }
  double total_fluid_mass() const;
  std::uint32_t centre_element() const { return centre_; }
  const std::vector<std::uint32_t>& mid_row() const { return mid_row_; }  // sorted by x
  nlohmann::json derived() const;        // dt, sizes, stages, wave speed, ...

 private:
  void setup(Lattice lattice);
  template <bool PlaneStrain, bool Fluid>
  void element_strain_impl();
  template <bool Uniform>
  void pair_stress_impl();
  template <bool Uniform>
  void pair_forces_impl();
  void setup_fluid();
  law::PoreFluidElement pore_fluid_law() const;
  void filtration_explicit(int substeps);
  void setup_implicit();
  void filtration_implicit();
  void hold_reservoirs();
  double explicit_bound() const;
  double pair_biot_pressure(std::uint32_t i, std::uint32_t j) const;

  Scene scene_;
  Lattice lattice_;
  std::vector<Material> materials_;
  Elements e_;
  Pairs p_;
  StageList stages_;
  std::vector<std::uint32_t> plastic_elements_, plastic_pairs_;
  std::vector<std::uint32_t> top_row_, bottom_row_, mid_row_;
  double dt_ = 0, time_ = 0, c_p_ = 0;
  double platen_arm_ = 0;  // sqrt(3) d / 4
  double top_displacement_ = 0, bottom_displacement_ = 0;
  double top_reaction_ = 0, bottom_reaction_ = 0;  // summed platen forces (N)
  std::int64_t steps_ = 0, broken_ = 0;
  EnergyLedger energy_;
  FluidLedger fluid_;
  std::vector<std::uint32_t> boundary_elements_, reservoir_elements_;
  std::uint32_t centre_ = 0;
  double fluid_dt_bound_ = 0;
  std::vector<double> conductance_sum_;
  struct PairConstants {
    double stiffness, mb_i, mb_j, love_weight, area, damping;
  } uniform_{};  // the constants of every pair when stages_.uniform_pairs
  struct ImplicitFiltration;  // Eigen's sparse solver state (engine/filtration.cpp)
  std::shared_ptr<ImplicitFiltration> implicit_;
};

}  // namespace hca
