#pragma once
// Whether a drawn fit line invents a feature the data do not have (issue: "drawn fits must not
// invent features"). Between two neighbouring data points (x_i, y_i) and (x_i+1, y_i+1) the line
// should stay in the band [min(y_i, y_i+1), max(y_i, y_i+1)]; its excursion there is how far it
// leaves that band:
//   excursion_i = max over line points x in [x_i, x_i+1] of
//                 max(0, min(y_i, y_i+1) - line(x), line(x) - max(y_i, y_i+1)),
// and the line's excursion is the largest over the gaps. A line passes when its excursion is at
// most the fit's residual scale, its largest absolute residual at the points (max_abs_residual):
// a line may be as far outside a gap's band as it is from its worst point, and no farther. (The
// rms residual would fail every fit whose residuals are not all equal: at a data point the line is
// outside the band by that point's residual, and some residuals exceed the rms.)
#include <vector>

namespace hca::fit {

struct LineExcursion {
  double excursion = 0;  // largest distance outside a gap's band (units of y)
  double at_x = 0;       // the line point where it is largest (the first gap's start when 0)
  int gap = -1;          // index i of that gap (points i and i + 1), -1 when no line point lies in a gap
};

// px ascending (at least 2 points); line points (lx, ly) in any order; points outside [px.front(),
// px.back()] are ignored.
LineExcursion line_excursion(const std::vector<double>& px, const std::vector<double>& py,
                             const std::vector<double>& lx, const std::vector<double>& ly);

// The residual scale of a fit: max_i |y_i - fit_i| (y and fit of equal length).
double max_abs_residual(const std::vector<double>& y, const std::vector<double>& fit);

}  // namespace hca::fit
