#include "fit/drawn_line.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace hca::fit {

LineExcursion line_excursion(const std::vector<double>& px, const std::vector<double>& py,
                             const std::vector<double>& lx, const std::vector<double>& ly) {
  assert(px.size() == py.size() && lx.size() == ly.size() && px.size() >= 2);
  assert(std::is_sorted(px.begin(), px.end()));
  LineExcursion out;
  for (std::size_t k = 0; k < lx.size(); ++k) {
    const double x = lx[k];
    if (!(x >= px.front() && x <= px.back())) continue;
    // the gap [x_i, x_i+1] holding x (a line point on a data point belongs to the gap on its left)
    std::size_t i = std::size_t(std::lower_bound(px.begin(), px.end(), x) - px.begin());
    i = i == 0 ? 0 : i - 1;
    const double lo = std::min(py[i], py[i + 1]), hi = std::max(py[i], py[i + 1]);
    const double e = std::max({0.0, lo - ly[k], ly[k] - hi});
    if (out.gap < 0 || e > out.excursion) {
      out.excursion = e;
      out.at_x = x;
      out.gap = int(i);
    }
  }
  return out;
}

double max_abs_residual(const std::vector<double>& y, const std::vector<double>& fit) {
  assert(y.size() == fit.size());
  double m = 0;
  for (std::size_t i = 0; i < y.size(); ++i) m = std::max(m, std::abs(y[i] - fit[i]));
  return m;
}

}  // namespace hca::fit
