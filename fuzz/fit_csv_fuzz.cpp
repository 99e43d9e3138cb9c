// libFuzzer harness: the fit's CSV reader (fit/table.*), read_csv and the accessors a fit uses
// (column, where, column_list). Bad input must end in hca::fit::FitError; anything else is a
// finding.
#include <cstddef>
#include <cstdint>

#include "fit/error.hpp"
#include "fit/table.hpp"
#include "fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = hca::fuzz::write_input("table.csv", data, size);
  try {
    const hca::fit::Table t = hca::fit::read_csv(path);
    for (const auto& row : t.rows)
      if (row.size() != t.columns.size()) __builtin_trap();
    (void)t.column_list();
    for (const auto& c : t.columns) (void)t.column(c);
    if (!t.rows.empty()) (void)t.where(t.rows.size() - 1);
    (void)t.column("no such column");
  } catch (const hca::fit::FitError&) {
  }
  return 0;
}
