#pragma once
// The engine's state, in columns (structure of arrays), listed once. Kernels take spans of the
// columns they touch. Columns of absent physics are left empty (size 0), never zero-filled.
#include <cstdint>
#include <vector>

namespace hca {

// Role of an element with respect to the loading boundary.
enum class Role : std::uint8_t { interior = 0, bottom_platen = 1, top_platen = 2 };

struct Elements {
  // kinematics (leapfrog: velocities live at half steps)
  std::vector<double> x, y, vx, vy, theta, omega;  // m, m/s, rad, rad/s
  // force accumulators of the current step
  std::vector<double> fx, fy, torque;              // N, N·m (per unit thickness)
  // inertia and geometry (fixed)
  std::vector<double> mass, inertia, volume;       // kg, kg·m², m³ (cell area × 1 m)
  std::vector<std::uint8_t> role;                  // Role
  std::vector<std::uint16_t> material;             // index into Simulation::materials
  // least-squares sums of the step: A = Σ Δu⊗r (xx, xy, yx, yy), B = Σ r⊗r (xx, xy, yy)
  std::vector<double> a_xx, a_xy, a_yx, a_yy, b_xx, b_xy, b_yy;
  // many-body predictor of this step: d sigma_mean (Pa)
  std::vector<double> dsigma_mean;
  // Love mean stress (tension positive) and the out-of-plane stress (plane strain only)
  std::vector<double> sxx, syy, sxy, szz;
  // platen reaction on platen-row elements (N), entering their Love stress
  std::vector<double> platen_fx, platen_fy;
  // plasticity (only with a plastic material): accumulated plastic shear and volume strain,
  // and this step's return (scale M, trial and final mean stress)
  std::vector<double> gamma_p, theta_p, ret_m, ret_mean_tr, ret_mean_fin;

  std::size_t size() const { return x.size(); }
};

struct Pairs {
  std::vector<std::uint32_t> i, j;
  std::vector<double> shift_x;      // periodic image of j seen from i: x_j + shift_x (m)
  std::vector<double> area;         // S_ij, contact length per unit thickness (m)
  std::vector<double> love_weight;  // q S / V (-), the pair's weight in the Love average
  std::vector<double> stiffness;    // k: d sigma = k d_r/r + ..., 2 G_i G_j/(G_i+G_j) x 2 (Pa)
  std::vector<double> mb_i, mb_j;   // many-body weights of d sigma_mean of i and j (-)
  std::vector<double> strength;     // sigma_c of the pair (with scatter) (Pa)
  std::vector<double> strength_ratio;  // lambda (-)
  std::vector<double> friction;     // mu after breaking (-)
  std::vector<double> damping;      // viscous coefficient (N·s/m), 0 if undamped
  std::vector<std::uint8_t> linked; // 1 linked (bonded), 0 unlinked (contact only)
  std::vector<std::uint8_t> breakable;
  // state: specific normal and tangential force (Pa), tension positive
  std::vector<double> sigma, tau;
  // geometry at the start of the step (from positions): unit normal i→j and length
  std::vector<double> nx, ny, r;
  // increments of the step: d_r / r and d_l / r (-)
  std::vector<double> dr_r, dl_r;

  std::size_t size() const { return i.size(); }
};

}  // namespace hca
