#pragma once
// A small numeric table (row-major), the input of every fit. Filled from a CSV file or by a caller
// (e.g. the sweep store from SQLite). Non-numeric cells are stored as NaN.
#include <cstddef>
#include <string>
#include <vector>

namespace hca::fit {

struct Table {
    std::vector<std::string> columns;        ///< column names, e.g. "loading.strain_rate"
    std::vector<std::vector<double>> rows;   ///< rows[i][j] = value of columns[j] in row i (NaN = empty/text)
    std::string source;                      ///< where it came from (file name), for messages; may be empty
    std::vector<std::size_t> lines;          ///< 1-based source line of each row; may be empty

    /// Index of a column, or -1.
    [[nodiscard]] long find(const std::string& name) const;
    /// True if the column exists.
    [[nodiscard]] bool has(const std::string& name) const { return find(name) >= 0; }
    /// Copy of one column. Throws FitError naming the column and listing those present.
    [[nodiscard]] std::vector<double> column(const std::string& name) const;
    /// "file:line" (or "row N") for messages about row i.
    [[nodiscard]] std::string where(std::size_t row) const;
    /// Comma-separated list of the column names (for messages).
    [[nodiscard]] std::string column_list() const;
};

/// Read a CSV file with a header line. Comma separated, optional double quotes (RFC 4180 style),
/// '#' lines ignored. Numbers are parsed locale-independently; empty or text cells become NaN.
/// Throws FitError "file:line: ..." on a missing file, an empty file or a row of the wrong width.
Table read_csv(const std::string& path);

/// Write columns (all the same length) as CSV with full round-trip precision.
void write_csv(const std::string& path, const std::vector<std::string>& names,
               const std::vector<std::vector<double>>& columns);

}  // namespace hca::fit
