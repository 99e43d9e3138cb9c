// P-wave speed (verification.md sec. 1) from a pulse's arrival across a periodic strip, within 2%.
// The pulse is smooth and ~25 d long, so lattice dispersion (group velocity error ~ (k d)^2/24) is
// well below 0.5%; the arrival is the time of the peak row velocity at two heights.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "scene_helpers.hpp"

using namespace hca;

namespace {
double measure_cp(const std::string& plane) {
  const Scene scene = test::scene_of({"scene.plane=" + plane, "sample.width=0.0016",
                                      "sample.height=0.06", "sample.element_size=0.0002",
                                      "sample.periodic_x=true", "numerics.damping=none"});
  Simulation sim(scene);
  const double cp = p_wave_speed(sim.materials()[0], scene.plane);
  const double T = 25 * scene.element_size_m / cp;
  sim.group("top").y = AxisDrive::free_motion();
  sim.group("bottom").y = AxisDrive::velocity([T](double t) {
    return t < T ? 1e-3 * std::pow(std::sin(std::numbers::pi * t / T), 2) : 0.0;
  });
  const auto& lat = sim.lattice();
  const int r1 = lat.rows / 4, r2 = 3 * lat.rows / 4;
  double best1 = 0, best2 = 0, t1 = 0, t2 = 0;
  const double t_end = T + 1.1 * (lat.rows * lat.row_spacing()) / cp;
  while (sim.time() < t_end) {
    sim.step();
    double v1 = 0, v2 = 0;
    const auto& e = sim.elements();
    for (std::size_t i = 0; i < e.size(); ++i) {
      if (lat.row[i] == r1) v1 += e.vy[i];
      if (lat.row[i] == r2) v2 += e.vy[i];
    }
    if (v1 > best1) { best1 = v1; t1 = sim.time(); }
    if (v2 > best2) { best2 = v2; t2 = sim.time(); }
  }
  const double speed = (r2 - r1) * lat.row_spacing() / (t2 - t1);
  return speed / cp;
}
}  // namespace

TEST(PWave, PlaneStrainSpeed) { EXPECT_NEAR(measure_cp("strain"), 1.0, 0.02); }
TEST(PWave, PlaneStressSpeed) { EXPECT_NEAR(measure_cp("stress"), 1.0, 0.02); }
