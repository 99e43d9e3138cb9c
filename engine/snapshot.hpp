#pragma once
// A snapshot of a sample's element columns by name, at one moment: what the engine exports for
// field files (sweep/fields writes it to HDF5 + XDMF) without callers reading its internals.
// Columns of absent physics are absent: plane stress has no szz, a dry scene no pore pressure.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace hca {

struct FieldSnapshot {
  std::string label;  // "strain_0.001", ..., "peak", "end"
  double time_s = 0;
  double strain = 0;  // the protocol's reading, in the loading sense
  std::int64_t step = 0;
  std::size_t count = 0;                                            // elements
  std::vector<double> xy;                                           // count x 2 (m)
  std::vector<std::pair<std::string, std::vector<double>>> fields;  // name -> count values
};

}  // namespace hca
