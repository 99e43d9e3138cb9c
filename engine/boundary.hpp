#pragma once
// Boundary groups: sets of elements driven together, one drive per direction (x, y).
//
//   free        the group's elements move under their pair forces alone
//   velocity    every element of the group has the prescribed velocity v(t); the force the
//               boundary exerts to impose it is the reaction, R = sum_i (m_i dv_i/dt - f_i)
//   traction    a traction q(t) (Pa, tension positive) acts on the group's outer face of width w:
//               each element gets q w / n
//   servo       a rigid body under a target force: all elements share one velocity, set each step
//               by a proportional servo on the force the sample exerts on the group,
//                   v = G (q(t) w + F_sample),        F_sample = sum_i f_i (pair forces, last step)
//               G = 1 / (rho c_P w): the boundary acts on the sample as a dashpot matched to its
//               P-wave impedance (waves reaching it are absorbed, not reflected), through which a
//               force q w pulls. The discrete loop x_{n+1} = x_n + G dt (q w - k x_n) converges
//               for G dt k < 2 (monotonically below 1); with k the stiffness of the group's row of
//               pairs, sqrt(3) G_s per element, G dt k = sqrt(3) G_s dt/(rho c_P d), about 0.1 for
//               the base material at dt_safety 0.15 (Simulation::derived reports it).
//
// Each group records its reactions and displacements in x and y; the energy ledger counts the
// work of every drive in both directions. A group whose reaction acts on the elements' outer face
// has a Love arm (the row's offset from that face, sqrt(3) d / 4 for a hexagonal row): the
// reaction then enters the elements' Love stress (model.md 11.4).
#include <cmath>
#include <cstdint>
#include <numbers>
#include <functional>
#include <string>
#include <vector>

namespace hca {

enum class DriveKind : std::uint8_t { free, velocity, traction, servo };

struct AxisDrive {
  DriveKind kind = DriveKind::free;
  std::function<double(double)> of_time;  // velocity (m/s), traction or target stress (Pa)

  static AxisDrive free_motion() { return {}; }
  static AxisDrive velocity(std::function<double(double)> v) { return {DriveKind::velocity, std::move(v)}; }
  static AxisDrive traction(std::function<double(double)> q) { return {DriveKind::traction, std::move(q)}; }
  static AxisDrive servo(std::function<double(double)> q) { return {DriveKind::servo, std::move(q)}; }
  const char* name() const {
    switch (kind) {
      case DriveKind::velocity: return "velocity";
      case DriveKind::traction: return "traction";
      case DriveKind::servo: return "servo";
      default: return "free";
    }
  }
};

// The smooth start of a drive (model.md 2, 10.13): a sinusoidal rise from 0 at t0 to 1 at
// t0 + duration, then 1: 0.5 (1 - cos(pi (t - t0) / duration)).
struct SmoothRamp {
  double t0 = 0, duration = 0;
  double operator()(double t) const {
    const double s = t - t0;
    if (s >= duration || duration <= 0) return 1.0;
    return s <= 0 ? 0.0 : 0.5 * (1 - std::cos(std::numbers::pi * s / duration));
  }
};

inline constexpr std::uint8_t kNoGroup = 255;

struct BoundaryGroup {
  std::string name;
  std::vector<std::uint32_t> elements;
  AxisDrive x, y;
  double load_width_m = 0;  // width a traction or target stress acts on (m per m thickness)
  double love_arm_m = 0;    // y offset of the outer face from the row (+ above, - below; 0: none)
  double servo_gain_m_s_N = 0;  // G of the servo drive (m/(s N))

  // state, updated by kick_drift
  double reaction_x_N = 0, reaction_y_N = 0;        // force the boundary exerts on the group
  double displacement_x_m = 0, displacement_y_m = 0;
  double velocity_x_m_s = 0, velocity_y_m_s = 0;    // this step's drive velocity (or group mean)
  double work_x_J = 0, work_y_J = 0;                // work of the boundary on the group
};

}  // namespace hca
