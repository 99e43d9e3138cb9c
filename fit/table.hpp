#pragma once
// A small numeric table (row-major), the input of every fit. Filled from a CSV file or by a caller
// (e.g. the sweep store from SQLite). Non-numeric cells are stored as NaN.
#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace hca::fit {

struct Table {
    std::vector<std::string> columns;        ///< column names, e.g. "loading.strain_rate"
    std::vector<std::vector<double>> rows;   ///< rows[i][j] = value of columns[j] in row i (NaN = empty/text)
    std::string source;                      ///< where it came from (file name), for messages; may be empty
    std::vector<std::size_t> lines;          ///< 1-based source line of each row; may be empty
    /// Values beyond the model's measured validity (engine/validity.hpp), by column: the rows whose
    /// value in that column a fit leaves out, with a warning that counts them, unless
    /// `keep_outside_validity` (`--include-outside-validity`). Filled by the study loader from each
    /// run's stored scene; a CSV table has none.
    std::map<std::string, std::vector<bool>> outside_validity;
    bool keep_outside_validity = false;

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
    /// Whether a fit leaves row i out because one of these columns' value there is beyond the
    /// model's validity (always false with keep_outside_validity).
    [[nodiscard]] bool left_out_as_invalid(std::size_t row, const std::vector<std::string>& cols) const;
    /// Those of `cols` with a value beyond the model's validity in some row (for the warning).
    [[nodiscard]] std::vector<std::string> flagged_columns(const std::vector<std::string>& cols) const;
};

/// The warning of a fit that left n rows out as beyond the model's validity (Table::outside_validity).
/// `columns`: those of the fit whose values were flagged.
std::string outside_validity_warning(std::size_t n, const std::vector<std::string>& columns);

/// Read a CSV file with a header line. Comma separated, optional double quotes (RFC 4180 style),
/// '#' lines ignored. Numbers are parsed locale-independently; empty or text cells become NaN.
/// Throws FitError "file:line: ..." on a missing file, an empty file or a row of the wrong width.
Table read_csv(const std::string& path);

/// Write columns (all the same length) as CSV with full round-trip precision.
void write_csv(const std::string& path, const std::vector<std::string>& names,
               const std::vector<std::vector<double>>& columns);

}  // namespace hca::fit
