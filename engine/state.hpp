#pragma once
// The engine's state, in columns (structure of arrays), listed once. Kernels take spans of the
// columns they touch. Columns of absent physics are left empty (size 0), never zero-filled.
#include <cstdint>
#include <vector>

namespace hca {

struct LeastSquaresSums {
  double a_xx, a_xy, a_yx, a_yy, b_xx, b_xy, b_yy, unused;
};

struct ForceSums {
  double fx, fy, torque, unused;
};

// Two doubles side by side, operated on lane by lane: each lane takes the IEEE operation the
// scalar code would, so results are bitwise those of scalar code, with half the loads, stores
// and arithmetic instructions where two columns always change together.
typedef double Lanes2 __attribute__((vector_size(16)));

// Workspace of the explicit filtration's sub-steps (fluid scenes with explicit filtration; empty
// otherwise), per element: what the sub-step loop reads or changes together, packed in lanes.
struct FiltrationLanes {
  std::vector<Lanes2> density_pressure;  // {m / V_pore (kg/m³), P (Pa)} at the sub-step's start
  std::vector<Lanes2> mass_moved;        // {fluid mass (kg), mass moved in this sub-step (kg)}
  std::vector<Lanes2> volume_storage;    // {V_pore (m³), storage dm/dP (kg/Pa)} of the step
  std::vector<std::uint64_t> pair_ij;    // i | j << 32 of each pair (fixed at set-up)
};

struct Elements {
  // kinematics (leapfrog: velocities live at half steps)
  // (no rotation angle: the pair law needs only the rotation rate, and nothing reads the angle)
  std::vector<double> x, y, vx, vy, omega;  // m, m/s, rad/s
  // force accumulators of the current step, N and N·m per unit thickness (packed like lsq: every
  // pair of the element adds to them)
  std::vector<ForceSums> force;
  // inertia and geometry (fixed)
  std::vector<double> mass, inertia, volume;       // kg, kg·m², m³ (cell area × 1 m)
  std::vector<std::uint8_t> group;                 // boundary group (kNoGroup: none)
  std::vector<std::uint16_t> material;             // index into Simulation::materials
  // least-squares sums of the step, A = Σ Δu⊗r and B = Σ r⊗r, one cache line per element (a
  // scratch column written by every pair of the element: packing it halves the step's cost)
  std::vector<LeastSquaresSums> lsq;
  // many-body drive of this step: D = c d sigma_mean - (2G/3K) a dP (Pa), laws/pore_fluid.hpp
  std::vector<double> dsigma_mean;
  // Love mean stress (tension positive; summed from zero each step by pair_stress, the boundary
  // reactions added by love_stress) and the out-of-plane stress (plane strain only)
  std::vector<double> sxx, syy, sxy, szz;
  // Drucker-Prager equivalent stress of the element (Pa), a bound for its pairs' check
  std::vector<double> dp_stress;
  // boundary reaction on elements of driven groups (N), entering their Love stress
  std::vector<double> boundary_fx, boundary_fy;
  // plasticity (only with a plastic material): accumulated plastic shear and volume strain,
  // and this step's return (scale M, trial and final mean stress)
  std::vector<double> gamma_p, theta_p, ret_m, ret_mean_tr, ret_mean_fin;
  // pore fluid (only in a scene with a [fluid] table): pore volume (m³), fluid mass (kg),
  // absolute pore pressure (Pa), the pressure the stresses carry (Pa), boundary conductance to the
  // reservoir (m²/(Pa s)), fixed-strain storage dm/dP (kg/Pa), fluid density m/V_pore (kg/m³,
  // a scratch column of the implicit filtration), reservoir flag (held at the boundary
  // pressure), and a flag for elements at a floor this step (P = 0 or closed pores)
  std::vector<double> pore_volume, fluid_mass, pore_pressure, pressure_applied;
  std::vector<double> boundary_conductance, storage, density;
  std::vector<double> permeability;  // k of the element (m²); pairs use the harmonic mean
  std::vector<double> hold_pressure;  // the pressure a reservoir element is held at (Pa)
  std::vector<std::uint8_t> reservoir, floored;

  std::size_t size() const { return x.size(); }
};

struct Pairs {
  std::vector<std::uint32_t> i, j;
  std::vector<double> shift_x;      // periodic image of j seen from i: x_j + shift_x (m); only
                                    // if some pair crosses a periodic seam
  std::vector<double> area;         // S_ij, contact length per unit thickness (m)
  std::vector<double> love_weight;  // q S / V (-), the pair's weight in the Love average
  std::vector<double> stiffness;    // k: d sigma = k d_r/r + ..., 2 G_i G_j/(G_i+G_j) x 2 (Pa)
  std::vector<double> mb_i, mb_j;   // weights of the elements' many-body drives D_i, D_j (-)
  std::vector<double> strength;     // sigma_c of the pair (with scatter) (Pa)
  std::vector<double> strength_ratio;  // lambda (-)
  std::vector<double> friction;     // mu after breaking (-)
  std::vector<double> damping;      // viscous coefficient (N·s/m), 0 if undamped
  std::vector<std::uint8_t> linked; // 1 linked (bonded), 0 unlinked (contact only)
  std::vector<std::uint8_t> breakable;
  std::vector<std::uint8_t> post_failure;  // law::PostFailure of the pair (breakable pairs)
  std::vector<std::uint8_t> contact; // 1 if the skeleton transmits force: linked, or unlinked with
                                     // compressive effective normal stress
  // state: specific normal and tangential force (Pa), tension positive
  std::vector<double> sigma, tau;
  // geometry at the start of the step (from positions): unit normal i→j and length
  std::vector<double> nx, ny, r;
  // increments of the step: d_r / r and d_l / r (-)
  std::vector<double> dr_r, dl_r;
  // filtration (only with fluid and k > 0): conductance S k_ij / (eta r0) (m²/(Pa s))
  std::vector<double> conductance;

  std::size_t size() const { return i.size(); }
};

}  // namespace hca
