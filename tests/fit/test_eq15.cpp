// Eq. 15 on one curve (fit/eq15.hpp): the derived quantities and the identifiability rule on
// seeded synthetic curves whose answer is known.
#include <cmath>

#include <gtest/gtest.h>

#include "fit/eq15.hpp"
#include "synth.hpp"

namespace hca::fit {
namespace {

// eq. 15 by hand: tau0 + tau1 / (1 + (c1 x)^-p) + tau2 exp(-c2 x)
double eq15(const std::vector<double>& th, double x) {
  return th[0] + th[1] / (1 + std::pow(th[3] * x, -th[5])) + th[2] * std::exp(-th[4] * x);
}

Table curve(const std::vector<double>& th, double noise_Pa, std::uint64_t seed) {
  test::Noise n(seed);
  const auto x = log_grid(1e6, 2e11, 20);  // A' from 1 MPa to 2e5 MPa, the shear studies' range
  std::vector<double> y;
  for (double a : x) y.push_back(eq15(th, a) + noise_Pa * n.gauss());
  return test::xy_table("a_fluid_shear_Pa", x, y);
}

// The interior minimum of a law with one, against a dense brute-force scan (1e-3 in log A'); none
// for a monotone law (tau2 = 0) and for one whose lowest value is at an end of the range.
TEST(Eq15, InteriorMinimumMatchesABruteForceScan) {
  const std::vector<double> th = {37e6, 10e6, 3e6, 1e-9, 1e-7, 1.0};
  double best = 0, vmin = INFINITY;
  for (double la = 6; la <= 11.3; la += 1e-3)
    if (const double v = eq15(th, std::pow(10, la)); v < vmin) {
      vmin = v;
      best = std::pow(10, la);
    }
  EXPECT_NEAR(std::log10(eq15_interior_minimum(th, 1e6, 2e11) / best), 0.0, 0.01);  // grid: 0.0067 decades
  EXPECT_TRUE(std::isnan(eq15_interior_minimum({37e6, 10e6, 0.0, 1e-9, 1e-7, 1.0}, 1e6, 2e11)));
  EXPECT_TRUE(std::isnan(eq15_interior_minimum(th, 1e8, 2e11)));  // the range starts right of the minimum
}

// A curve with a minimum 0.8 % deep at A' = 34 MPa (a rise of 2.3 MPa to the smallest A'), 0.03 MPa
// of noise: all six parameters are fitted, A'_crit and the two limits are identified and within three
// of their bootstrap errors of the truth.
TEST(Eq15, RecoversTheMinimumAndTheLimits) {
  const std::vector<double> th = {37e6, 10e6, 3e6, 1e-9, 1e-7, 1.0};
  const double truth = eq15_interior_minimum(th, 1e6, 2e11);
  const Eq15Fit f = fit_eq15(curve(th, 0.03e6, 7), 200);
  EXPECT_FALSE(f.has_reduced);
  EXPECT_EQ(f.used, "eq. 15");
  ASSERT_TRUE(std::isfinite(f.crit.value));
  EXPECT_TRUE(f.crit.identified);
  EXPECT_GT(f.crit.error, 0.0);
  EXPECT_LT(std::abs(f.crit.value - truth), 3 * f.crit.error) << f.crit.value << " vs " << truth;
  EXPECT_LT(std::abs(f.high.value - 47e6), 3 * f.high.error) << f.high.value;
  EXPECT_LT(std::abs(f.low.value - 40e6), 3 * f.low.error) << f.low.value;
  EXPECT_TRUE(f.low.identified);
}

// A monotone curve (tau2 = 0, the shape the shear studies find): the exp term is not identified,
// the fit with tau2 = 0 is used, it has no A'_crit, and its p is within three errors of the truth.
TEST(Eq15, MonotoneCurveLeavesTheExpTermUnidentified) {
  const std::vector<double> th = {37e6, 10e6, 0.0, 1e-9, 1e-7, 0.6};
  const Eq15Fit f = fit_eq15(curve(th, 0.03e6, 11), 200);
  ASSERT_TRUE(f.has_reduced);
  EXPECT_EQ(f.used, "eq. 15 with τ2 = 0");
  const bool exp_unidentified =
      std::find(f.unidentified.begin(), f.unidentified.end(), "tau2") != f.unidentified.end() ||
      std::find(f.unidentified.begin(), f.unidentified.end(), "c2") != f.unidentified.end();
  EXPECT_TRUE(exp_unidentified);
  EXPECT_FALSE(f.crit.identified);
  EXPECT_FALSE(f.c2.identified);
  EXPECT_LT(std::abs(f.p.value - 0.6), 3 * f.p.error) << f.p.value << " ± " << f.p.error;
  EXPECT_LT(std::abs(f.low.value - 37e6), 3 * f.low.error) << f.low.value;
}

// The same monotone curve over A' up to 2e5 MPa, where it is still 0.9 % below its A' -> infinity
// level: given that level (the k = 0 run), the fit holds tau0 + tau1 there and c1 and p are
// identified and within three errors of the truth.
TEST(Eq15, AnchoredAtTheUndrainedLevelIdentifiesC1AndP) {
  const std::vector<double> th = {37e6, 10e6, 0.0, 1e-9, 1e-7, 0.6};
  const Eq15Fit f = fit_eq15(curve(th, 0.03e6, 11), 200, 47e6);
  ASSERT_TRUE(f.anchored);
  EXPECT_EQ(f.used, "eq. 15 with τ2 = 0 and τ0 + τ1 = τc(k = 0)");
  EXPECT_DOUBLE_EQ(f.high.value, 47e6);
  EXPECT_TRUE(f.c1.identified);
  EXPECT_TRUE(f.p.identified);
  EXPECT_LT(std::abs(f.c1.value - 1e-9), 3 * f.c1.error) << f.c1.value << " ± " << f.c1.error;
  EXPECT_LT(std::abs(f.p.value - 0.6), 3 * f.p.error) << f.p.value << " ± " << f.p.error;
  EXPECT_LT(std::abs(f.low.value - 37e6), 3 * f.low.error) << f.low.value;
}

}  // namespace
}  // namespace hca::fit
