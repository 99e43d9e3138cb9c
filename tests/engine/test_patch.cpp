// Patch test (verification.md sec. 1): an affine strain increment applied to every element gives
// Hooke's stress in every interior element and zero net force on it. The hexagonal packing makes
// this exact up to rounding, so the tolerance is 1e-10 relative (rounding of sums of ~6 terms of
// size |sigma| is ~1e-15; 1e-10 leaves room for cancellation in the least-squares solve).
#include <gtest/gtest.h>

#include <cmath>

#include "scene_helpers.hpp"

using namespace hca;

namespace {

void patch_test(const std::string& plane, bool periodic) {
  const Scene scene = test::scene_of({"scene.plane=" + plane, "sample.width=0.004",
                                      "sample.height=0.004", "sample.element_size=0.0002",
                                      std::string("sample.periodic_x=") + (periodic ? "true" : "false"),
                                      "numerics.damping=none"});
  Simulation sim(scene);
  sim.group("top").y = AxisDrive::free_motion();  // free boundaries: the strain is imposed on every element
  sim.group("bottom").y = AxisDrive::free_motion();
  const double exx = 1.0e-6, eyy = -0.7e-6, exy = 0.4e-6;
  auto& e = sim.elements();
  const double dt = sim.dt();
  for (std::size_t i = 0; i < e.size(); ++i) {
    e.vx[i] = (exx * e.x[i] + exy * e.y[i]) / dt;
    e.vy[i] = (exy * e.x[i] + eyy * e.y[i]) / dt;
  }
  if (periodic) {
    // a velocity that varies along x is not periodic: impose simple shear du_x/dy = 2 eps_xy plus
    // eps_yy, whose rigid-rotation part (-eps_xy) the elements must share
    for (std::size_t i = 0; i < e.size(); ++i) {
      e.vx[i] = 2 * exy * e.y[i] / dt;
      e.vy[i] = eyy * e.y[i] / dt;
      e.omega[i] = -exy / dt;
    }
  }
  const double Exx = periodic ? 0 : exx, Exy = exy, Eyy = eyy;
  sim.step();

  const Material& m = sim.materials()[0];
  const double G = m.shear_modulus_Pa, lam = m.lame_lambda_Pa;
  const double tr2 = Exx + Eyy;
  const double lam_eff = plane == "stress" ? lam * 2 * G / (lam + 2 * G) : lam;
  const double hxx = lam_eff * tr2 + 2 * G * Exx, hyy = lam_eff * tr2 + 2 * G * Eyy,
               hxy = 2 * G * Exy, hzz = lam * tr2;
  const double scale = std::max({std::abs(hxx), std::abs(hyy), std::abs(hxy)});

  std::vector<int> links(e.size(), 0);
  const auto& p = sim.pairs();
  for (std::size_t k = 0; k < p.size(); ++k) {
    ++links[p.i[k]];
    ++links[p.j[k]];
  }
  int interior = 0;
  double worst_stress = 0, worst_force = 0;
  const double pair_force = scale * p.area[0];
  for (std::size_t i = 0; i < e.size(); ++i) {
    if (links[i] != 6) continue;
    ++interior;
    worst_stress = std::max({worst_stress, std::abs(e.sxx[i] - hxx) / scale,
                             std::abs(e.syy[i] - hyy) / scale, std::abs(e.sxy[i] - hxy) / scale});
    if (plane == "strain") worst_stress = std::max(worst_stress, std::abs(e.szz[i] - hzz) / scale);
    worst_force = std::max(worst_force, std::hypot(e.force[i].fx, e.force[i].fy) / pair_force);
  }
  EXPECT_GT(interior, 100);
  EXPECT_LT(worst_stress, 1e-10) << plane << (periodic ? " periodic" : "");
  EXPECT_LT(worst_force, 1e-10) << plane << (periodic ? " periodic" : "");
}

}  // namespace

TEST(PatchTest, PlaneStressHookeExact) { patch_test("stress", false); }
TEST(PatchTest, PlaneStrainHookeExact) { patch_test("strain", false); }
TEST(PatchTest, PeriodicPlaneStrainHookeExact) { patch_test("strain", true); }
