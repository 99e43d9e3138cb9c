// Dry strength (verification.md sec. 2) at W/d = 40: uniaxial compression reaches sigma_c and
// uniaxial tension sigma_c / lambda, within 3% (the tolerance; a homogeneous hexagonal
// sample fails everywhere at once, model.md 11.7, so the measured error is ~0.1%: the 3% budget
// covers boundary-layer and rate effects).
#include <gtest/gtest.h>

#include <cstdio>

#include "engine/run.hpp"
#include "scene_helpers.hpp"

using namespace hca;

TEST(DryStrength, CompressionReachesSigmaC) {
  const Scene s = test::scene_of({"sample.width=0.01", "sample.element_size=0.00025",
                                  "loading.strain_rate=25"});
  const RunResult r = run_scene(s);
  ASSERT_EQ(r.status, "ok") << r.message;
  const double strength = r.outcomes["strength_Pa"].get<double>();
  std::printf("dry compression: %.5f sigma_c\n", strength / 70e6);
  // measured +0.135% (W/d = 40: the first break decided at the 1e-3 level, model.md 11.7);
  // 0.5% is 5% of the Fig. 1a transition (7 MPa), so a shift of the effect we study shows
  EXPECT_NEAR(strength / 70e6, 1.0, 0.005) << strength;
  RecordProperty("strength_ratio", std::to_string(strength / 70e6));
}

TEST(DryStrength, TensionReachesSigmaCOverLambda) {
  const Scene s = test::scene_of({"sample.width=0.01", "sample.element_size=0.00025",
                                  "loading.strain_rate=25", "loading.direction=tension"});
  const RunResult r = run_scene(s);
  ASSERT_EQ(r.status, "ok") << r.message;
  const double strength = r.outcomes["strength_Pa"].get<double>();
  std::printf("dry tension: %.5f sigma_c / lambda\n", strength / (70e6 / 3));
  // measured -0.19%; tolerance 0.5% as for compression
  EXPECT_NEAR(strength / (70e6 / 3), 1.0, 0.005) << strength;
  RecordProperty("strength_ratio", std::to_string(strength / (70e6 / 3)));
}

TEST(DryStrength, QuasiStaticRateIndependent) {
  // Halving the rate moves the dry peak by less than 0.5% (model.md 6.8 measured < 0.1%).
  auto run = [](const std::string& rate) {
    const Scene s = test::scene_of({"sample.width=0.005", "sample.element_size=0.00025",
                                    "loading.strain_rate=" + rate});
    return run_scene(s).outcomes["strength_Pa"].get<double>();
  };
  EXPECT_NEAR(run("12.5") / run("25"), 1.0, 0.005);
}
