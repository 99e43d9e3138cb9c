// The validity envelope (engine/validity.hpp, docs/model.md "The validity envelope"): the inertia
// number at hand-computed points, and each limit flagged just outside it and not just inside.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <fmt/format.h>

#include "engine/validity.hpp"
#include "tests/engine/scene_helpers.hpp"

using namespace hca;

namespace {

std::vector<std::string> names(const Scene& s) {
  std::vector<std::string> v;
  for (const auto& f : validity_flags(s.resolved)) v.push_back(f.name);
  return v;
}

Scene uniaxial(double rate, std::initializer_list<std::string> extra = {}) {
  ParamSet p;
  p.file = "<test>";
  apply_override(p, fmt::format("loading.strain_rate={:.17g}", rate), "<test>");
  for (const auto& s : extra) apply_override(p, s, "<test>");
  return resolve_scene(p);
}

Scene shear(double rate, double inertia_rate = 0) {
  return test::scene_of({"scene.kind=shear", "sample.height=0.01", "sample.element_size=0.00024",
                         fmt::format("loading.strain_rate={:.17g}", rate),
                         fmt::format("numerics.inertia_strain_rate={:.17g}", inertia_rate)});
}

const std::vector<std::string> kNone{}, kPeak{"inertia:peak"}, kBoth{"inertia:peak", "inertia:first_failure"};

}  // namespace

// The Fig. 1 sample (H = 20 mm, E = 15 GPa, sigma_c = 70 MPa, nu = (3K - E)/(6K) = 0.3, plane
// stress c_P = sqrt(E / (rho (1 - nu^2))) = 2620.8 m/s): I = eps_dot H E / (c_P sigma_c).
TEST(Validity, InertiaNumberOfTheFig1Sample) {
  const double cp = std::sqrt(15e9 / (2400 * (1 - 0.3 * 0.3)));
  EXPECT_NEAR(inertia_number(uniaxial(25).resolved), 25 * 0.02 * 15e9 / (cp * 70e6), 1e-12);
  EXPECT_NEAR(inertia_number(uniaxial(25).resolved), 0.04088, 1e-5);
  // a stress-driven test has no rate limit
  EXPECT_EQ(inertia_number(uniaxial(500, {"loading.mode=stress", "loading.target_stress=1e6", "run.max_time=1"}).resolved), 0);
}

// Uniaxial: the peak up to 0.045 (27.52 1/s), the first failure up to 0.165 (100.9 1/s).
TEST(Validity, UniaxialLimitsOnBothSides) {
  EXPECT_EQ(names(uniaxial(25)), kNone);
  EXPECT_EQ(names(uniaxial(27.4)), kNone);
  EXPECT_EQ(names(uniaxial(27.7)), kPeak);
  EXPECT_EQ(names(uniaxial(100)), kPeak);
  EXPECT_EQ(names(uniaxial(101.5)), kBoth);
  const auto f = validity_flags(uniaxial(500).resolved);
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f[0].text, "inertia number 0.818 > 0.045");
  EXPECT_EQ(f[0].outcomes, (std::vector<std::string>{"strength_Pa", "strain_at_peak"}));
  EXPECT_EQ(f[1].outcomes, (std::vector<std::string>{"first_failure_stress_Pa", "first_failure_strain"}));
}

// Shear (L = 10 mm, plane strain c_P = sqrt((K + 4G/3)/rho) = 2900.6 m/s): tau_c up to 0.037
// (50 1/s), the first failure up to 0.074 (100 1/s); a mass-scaled run counts at its inertia rate.
TEST(Validity, ShearLimitsOnBothSides) {
  EXPECT_NEAR(inertia_number(shear(50).resolved), 50 * 0.01 * 15e9 / (2900.5968 * 70e6), 1e-6);
  EXPECT_EQ(names(shear(50)), kNone);
  EXPECT_EQ(names(shear(51)), kPeak);
  EXPECT_EQ(names(shear(100)), kPeak);
  EXPECT_EQ(names(shear(101)), kBoth);
  EXPECT_EQ(names(shear(5000)), kBoth);
  EXPECT_EQ(names(shear(12.5, 50)), kNone);  // the inertia of 50 1/s: inside
}
