// Dry uniaxial compression recovers E and nu (verification.md sec. 1) within 1%: the slope of the
// platen stress against the platen strain, and the mid-height lateral strain. The 1% is the issue's
// tolerance; the measured geometric nonlinearity and dynamics bias is about +0.1% (E) and +0.5% (nu).
#include <gtest/gtest.h>

#include "scene_helpers.hpp"

using namespace hca;

namespace {
void elastic_constants(const std::string& plane) {
  const Scene scene = test::scene_of({"scene.plane=" + plane, "sample.width=0.005",
                                      "sample.element_size=0.00025", "solid.fracture=false",
                                      "loading.strain_rate=25"});
  Simulation sim(scene);
  const auto c = test::load_to(sim, 1.5e-3);
  const Material& m = sim.materials()[0];
  const double nu = m.poisson_ratio, E = m.young_modulus_Pa;
  const double E_expect = plane == "stress" ? E : E / (1 - nu * nu);
  const double nu_expect = plane == "stress" ? nu : nu / (1 - nu);
  const double E_meas = test::slope(c.strain, c.stress, 0.5e-3, 1.5e-3);
  const double nu_meas = test::slope(c.strain, c.lateral, 0.5e-3, 1.5e-3);  // lateral is +
  EXPECT_NEAR(E_meas / E_expect, 1.0, 0.01) << "E = " << E_meas;
  EXPECT_NEAR(nu_meas / nu_expect, 1.0, 0.01) << "nu = " << nu_meas;
  ::testing::Test::RecordProperty("E_ratio", std::to_string(E_meas / E_expect));
  ::testing::Test::RecordProperty("nu_ratio", std::to_string(nu_meas / nu_expect));
}
}  // namespace

TEST(DryElastic, PlaneStressRecoversEandNu) { elastic_constants("stress"); }
TEST(DryElastic, PlaneStrainRecoversEandNu) { elastic_constants("strain"); }
