#include "engine/lattice.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numeric>
#include <random>

namespace hca {

double Lattice::row_spacing() const { return std::sqrt(3.0) / 2 * d; }

int hex_lattice_rows(double height_m, double d_m) {
  const double h = std::sqrt(3.0) / 2 * d_m;  // Lattice::row_spacing()
  int rows = int(std::lround(height_m / h));
  if (rows % 2 == 0) rows += (height_m / h > rows) ? 1 : -1;
  return std::max(rows, 3);
}

Lattice make_hex_lattice(double width_m, double height_m, double d_m, bool periodic_x) {
  Lattice L;
  L.d = d_m;
  L.periodic_x = periodic_x;
  L.per_row = std::max(1, int(std::lround(width_m / d_m)));
  const double h = L.row_spacing();
  L.rows = hex_lattice_rows(height_m, d_m);
  const int n = L.per_row;
  L.period_x = periodic_x ? n * d_m : 0;

  std::vector<int> start(L.rows + 1, 0);
  for (int r = 0; r < L.rows; ++r) {
    const bool long_row = (r % 2 == 1) && !periodic_x;
    const int count = long_row ? n + 1 : n;
    start[r + 1] = start[r] + count;
    for (int k = 0; k < count; ++k) {
      const double xk = (r % 2 == 0) ? (k + 0.5) * d_m : k * d_m;
      L.x.push_back(xk);
      L.y.push_back(r * h);
      L.row.push_back(r);
    }
  }
  auto id = [&](int r, int k) { return std::uint32_t(start[r] + k); };
  for (int r = 0; r < L.rows; ++r) {
    const int count = start[r + 1] - start[r];
    // within the row
    for (int k = 0; k + 1 < count; ++k) L.pairs.push_back({id(r, k), id(r, k + 1), 0.0});
    if (periodic_x && count > 2) L.pairs.push_back({id(r, count - 1), id(r, 0), L.period_x});
    if (r + 1 >= L.rows) continue;
    // to the next row: the even-row element k at (k + 1/2) d touches odd-row elements at k d and
    // (k + 1) d
    const int re = (r % 2 == 0) ? r : r + 1, ro = (r % 2 == 0) ? r + 1 : r;
    for (int k = 0; k < n; ++k) {
      const std::uint32_t e = id(re, k);
      const std::uint32_t left = id(ro, k);
      if (!periodic_x) {
        L.pairs.push_back({std::min(e, left), std::max(e, left), 0.0});
        const std::uint32_t right = id(ro, k + 1);
        L.pairs.push_back({std::min(e, right), std::max(e, right), 0.0});
      } else {
        L.pairs.push_back({e, left, 0.0});
        if (k + 1 < n) L.pairs.push_back({e, id(ro, k + 1), 0.0});
        else L.pairs.push_back({e, id(ro, 0), L.period_x});
      }
    }
  }
  return L;
}

void shuffle_elements(Lattice& L, std::uint64_t seed) {
  const std::size_t N = L.size();
  std::vector<std::uint32_t> perm(N);  // perm[old] = new
  std::iota(perm.begin(), perm.end(), 0u);
  std::mt19937_64 rng(seed);
  std::shuffle(perm.begin(), perm.end(), rng);
  std::vector<double> x(N), y(N);
  std::vector<int> row(N);
  for (std::size_t o = 0; o < N; ++o) {
    x[perm[o]] = L.x[o];
    y[perm[o]] = L.y[o];
    row[perm[o]] = L.row[o];
  }
  L.x = std::move(x);
  L.y = std::move(y);
  L.row = std::move(row);
  for (auto& p : L.pairs) {
    p.i = perm[p.i];
    p.j = perm[p.j];
  }
  std::shuffle(L.pairs.begin(), L.pairs.end(), rng);
}

}  // namespace hca
