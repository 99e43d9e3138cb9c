#pragma once
// Hexagonal close packing of equal elements in a W x H sample (model.md 3.5, 11.2).
//
// Rows are sqrt(3)/2 d apart. Free lateral faces: rows alternate n and n+1 elements with the
// short rows (n = W/d) at both platens (odd row count), which makes uniform uniaxial stress an
// exact equilibrium. Periodic in x: every row has n elements, odd rows shifted by d/2, period
// n d. Pairs are the nearest neighbours (six in the bulk), all linked at set-up.
#include <cstdint>
#include <vector>

namespace hca {

struct LatticePair {
  std::uint32_t i, j;
  double shift_x;  // x_j + shift_x - x_i is the separation (periodic seam: +-period)
};

struct Lattice {
  double d = 0;                  // element size (centre distance) (m)
  int per_row = 0;               // n: elements of a short row (W/d)
  int rows = 0;
  bool periodic_x = false;
  double period_x = 0;           // n d if periodic
  std::vector<double> x, y;      // centres (m)
  std::vector<int> row;          // row of each element
  std::vector<LatticePair> pairs;

  std::size_t size() const { return x.size(); }
  double row_spacing() const;    // sqrt(3)/2 d
  double platen_distance() const { return (rows - 1) * row_spacing(); }  // L0 between platen rows
  double load_width() const { return per_row * d; }  // d x (pairs crossing a row gap)/2
};

// The odd number of rows nearest to H / (sqrt(3)/2 d), at least 3: the rows make_hex_lattice lays.
int hex_lattice_rows(double height_m, double d_m);
// rows: hex_lattice_rows(H, d).
Lattice make_hex_lattice(double width_m, double height_m, double d_m, bool periodic_x);
// Renumbers elements by a seeded random permutation (for order-independence tests).
void shuffle_elements(Lattice& lattice, std::uint64_t seed);

}  // namespace hca
