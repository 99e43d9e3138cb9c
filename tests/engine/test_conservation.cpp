// Conservation and invariance: Newton's third law on every pair, bounded energy drift of an
// undamped elastic run, and results independent of the order of elements in memory.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "scene_helpers.hpp"

using namespace hca;

namespace {
Scene free_scene(const std::string& damping = "none") {
  return test::scene_of({"sample.width=0.004", "sample.height=0.004",
                         "sample.element_size=0.0002", "solid.fracture=false",
                         "numerics.damping=" + damping});
}
void shake(Simulation& sim, std::uint64_t seed, double amplitude) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-amplitude, amplitude);
  auto& e = sim.elements();
  for (std::size_t i = 0; i < e.size(); ++i) {
    e.vx[i] = u(rng);
    e.vy[i] = u(rng);
    e.omega[i] = u(rng) / sim.lattice().d;
  }
}
}  // namespace

// Sum of all forces and of all moments (about the origin) on a free sample vanish to rounding:
// every pair puts +F on i, -F on j and the same torque q S tau on both (1e-12 of the summed
// magnitudes: rounding of ~1e4 terms).
TEST(Conservation, NewtonThirdLawOnEveryPair) {
  Simulation sim(free_scene("pair_viscous"));
  sim.group("top").y = AxisDrive::free_motion();
  sim.group("bottom").y = AxisDrive::free_motion();
  shake(sim, 7, 0.05);
  for (int s = 0; s < 50; ++s) sim.step();
  const auto& e = sim.elements();
  double fx = 0, fy = 0, mz = 0, fabs_sum = 0, mabs_sum = 0;
  for (std::size_t i = 0; i < e.size(); ++i) {
    fx += e.force[i].fx;
    fy += e.force[i].fy;
    const double m = e.x[i] * e.force[i].fy - e.y[i] * e.force[i].fx + e.force[i].torque;
    mz += m;
    fabs_sum += std::hypot(e.force[i].fx, e.force[i].fy);
    mabs_sum += std::abs(m);
  }
  ASSERT_GT(fabs_sum, 0);
  EXPECT_LT(std::hypot(fx, fy) / fabs_sum, 1e-12);
  EXPECT_LT(std::abs(mz) / mabs_sum, 1e-12);
}

// Undamped free vibration: kinetic energy + work stored by the pair forces stays at its start
// value. Leapfrog keeps the energy error bounded and oscillating at O((omega dt)^2); a random
// velocity field puts energy into the highest lattice modes (omega dt ~ 0.3 at dt = 0.15 d/c_P),
// measured: a 0.7% offset within the first steps, then flat. Bounds: 2% on the error, and 1e-3 on
// the secular drift (mean of steps 1000-4000 minus mean of steps 0-1000); the lagged many-body
// scheme of model.md 11.1 grew by 1e9 and would break both at once.
TEST(Conservation, UndampedEnergyDriftBounded) {
  Simulation sim(free_scene());
  sim.group("top").y = AxisDrive::free_motion();
  sim.group("bottom").y = AxisDrive::free_motion();
  shake(sim, 11, 0.01);
  // Leapfrog velocities live at half steps: the kinetic energy at step n uses the mean of the
  // velocities before and after the kick of step n, the stored work is the one up to step n.
  auto& e = sim.elements();
  auto velocities = [&] {
    std::vector<double> v(e.vx);
    v.insert(v.end(), e.vy.begin(), e.vy.end());
    v.insert(v.end(), e.omega.begin(), e.omega.end());
    return v;
  };
  const std::size_t N = e.size();
  auto kinetic = [&](const std::vector<double>& a, const std::vector<double>& b) {
    double k = 0;
    for (std::size_t i = 0; i < N; ++i) {
      const double vx = 0.5 * (a[i] + b[i]), vy = 0.5 * (a[N + i] + b[N + i]),
                   w = 0.5 * (a[2 * N + i] + b[2 * N + i]);
      k += 0.5 * e.mass[i] * (vx * vx + vy * vy) + 0.5 * e.inertia[i] * w * w;
    }
    return k;
  };
  sim.step();
  std::vector<double> before = velocities();
  double work_before = sim.energy().internal_work;
  double e0 = -1, worst = 0, early = 0, late = 0;
  for (int s = 0; s < 4000; ++s) {
    sim.step();
    std::vector<double> after = velocities();
    const double total = kinetic(before, after) + work_before;
    if (e0 < 0) e0 = total;
    worst = std::max(worst, std::abs(total - e0) / e0);
    (s < 1000 ? early : late) += (s < 1000 ? 1.0 / 1000 : 1.0 / 3000) * (total - e0) / e0;
    before = std::move(after);
    work_before = sim.energy().internal_work;
  }
  RecordProperty("energy_error_max", std::to_string(worst));
  RecordProperty("energy_drift", std::to_string(late - early));
  std::cout << "undamped energy: max error " << worst << ", secular drift " << late - early << "\n";
  EXPECT_LT(worst, 0.02);
  EXPECT_LT(std::abs(late - early), 1e-3);
}

// The same sample with its elements (and pairs) stored in a random order gives the same curve:
// before failure to 1e-9 relative (only the order of floating-point sums differs), and the same
// strength to 1e-6.
TEST(Conservation, ResultsIndependentOfElementOrder) {
  const Scene s = test::scene_of({"sample.width=0.003", "sample.element_size=0.00025",
                                  "loading.strain_rate=50"});
  Lattice ordered = make_hex_lattice(s.width_m, s.height_m, s.element_size_m, false);
  Lattice shuffled = ordered;
  shuffle_elements(shuffled, 42);
  Simulation a(s, ordered), b(s, shuffled);
  double peak_a = 0, peak_b = 0, worst = 0;
  for (int k = 0; k < 200000 && (a.broken_pairs() == 0 || -sigma_yy_platens(a) > 0.5 * peak_a); ++k) {
    a.step();
    b.step();
    const double sa = -sigma_yy_platens(a), sb = -sigma_yy_platens(b);
    peak_a = std::max(peak_a, sa);
    peak_b = std::max(peak_b, sb);
    if (a.broken_pairs() == 0 && sa > 1e6) worst = std::max(worst, std::abs(sa - sb) / sa);
  }
  EXPECT_GT(a.broken_pairs(), 0);
  EXPECT_LT(worst, 1e-9);
  EXPECT_NEAR(peak_b / peak_a, 1.0, 1e-6);
}
