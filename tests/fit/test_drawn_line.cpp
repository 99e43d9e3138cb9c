// The drawn-line check (fit/drawn_line.hpp) at hand-computed points: a line that stays between
// its neighbouring points passes with excursion 0; one that bends past them is measured by how far.
#include <cmath>

#include <gtest/gtest.h>

#include "fit/drawn_line.hpp"

namespace hca::fit {
namespace {

const std::vector<double> px = {0, 1, 2}, py = {0, 1, 1};

TEST(DrawnLine, ALineThroughThePointsStaysInEveryBand) {
  // the polyline itself, sampled at the points and half-way: inside [0, 1] and [1, 1]
  const auto e = line_excursion(px, py, {0, 0.5, 1, 1.5, 2}, {0, 0.5, 1, 1, 1});
  EXPECT_EQ(e.excursion, 0.0);
  EXPECT_EQ(e.gap, 0);
}

TEST(DrawnLine, ABendPastTheNeighbouringPointsIsMeasured) {
  // at x = 1.5 the band of points 1 and 2 is [1, 1]: a line value of 1.3 leaves it by 0.3; at
  // x = 0.5 the band is [0, 1] and -0.2 leaves it by 0.2: the largest, 0.3, in gap 1
  const auto e = line_excursion(px, py, {0.5, 1.5}, {-0.2, 1.3});
  EXPECT_NEAR(e.excursion, 0.3, 1e-15);
  EXPECT_EQ(e.gap, 1);
  EXPECT_EQ(e.at_x, 1.5);
}

TEST(DrawnLine, PointsOutsideTheDataRangeAreIgnored) {
  const auto e = line_excursion(px, py, {-1, 3, 1.0}, {100, 100, 1.0});
  EXPECT_EQ(e.excursion, 0.0);
  EXPECT_EQ(e.gap, 0);  // x = 1 belongs to the gap on its left
  const auto none = line_excursion(px, py, {5}, {0});
  EXPECT_EQ(none.gap, -1);
}

TEST(DrawnLine, ResidualScaleIsTheLargestAbsoluteResidual) {
  EXPECT_DOUBLE_EQ(max_abs_residual({1, 2, 3}, {1.5, 1.0, 3.25}), 1.0);  // |2 - 1|
  EXPECT_DOUBLE_EQ(max_abs_residual({1, 2}, {1, 2}), 0.0);
}

}  // namespace
}  // namespace hca::fit
