#include "fit/table.hpp"

#include <charconv>
#include <cmath>
#include <algorithm>
#include <fstream>
#include <limits>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "fit/error.hpp"

namespace hca::fit {

long Table::find(const std::string& name) const {
    for (std::size_t j = 0; j < columns.size(); ++j)
        if (columns[j] == name) return static_cast<long>(j);
    return -1;
}

bool Table::left_out_as_invalid(std::size_t row, const std::vector<std::string>& cols) const {
    if (keep_outside_validity) return false;
    for (const auto& c : cols) {
        const auto it = outside_validity.find(c);
        if (it != outside_validity.end() && row < it->second.size() && it->second[row]) return true;
    }
    return false;
}

std::vector<std::string> Table::flagged_columns(const std::vector<std::string>& cols) const {
    std::vector<std::string> out;
    for (const auto& c : cols) {
        const auto it = outside_validity.find(c);
        if (it != outside_validity.end() && std::find(it->second.begin(), it->second.end(), true) != it->second.end())
            out.push_back(c);
    }
    return out;
}

std::string outside_validity_warning(std::size_t n, const std::vector<std::string>& columns) {
    return fmt::format("{} {} left out: their {} {} beyond the model's measured validity there (docs/model.md, \"The validity "
                       "envelope\"); --include-outside-validity keeps them",
                       n, n == 1 ? "row" : "rows", fmt::join(columns, " or "), columns.size() == 1 ? "is" : "are");
}

std::string Table::column_list() const {
    std::string s;
    for (std::size_t j = 0; j < columns.size(); ++j) s += (j ? ", " : "") + columns[j];
    return s.empty() ? "(none)" : s;
}

std::vector<double> Table::column(const std::string& name) const {
    const long j = find(name);
    if (j < 0)
        throw FitError(fmt::format("{}: no column '{}'; columns present: {}",
                                   source.empty() ? "table" : source, name, column_list()));
    std::vector<double> out;
    out.reserve(rows.size());
    for (const auto& r : rows) out.push_back(static_cast<std::size_t>(j) < r.size() ? r[j] : std::nan(""));
    return out;
}

std::string Table::where(std::size_t row) const {
    if (!source.empty() && row < lines.size()) return fmt::format("{}:{}", source, lines[row]);
    return fmt::format("{}row {}", source.empty() ? "" : source + ": ", row + 1);
}

namespace {

std::string trim(const std::string& s) {
    const auto b = s.find_first_not_of(" \t\r");
    if (b == std::string::npos) return {};
    const auto e = s.find_last_not_of(" \t\r");
    return s.substr(b, e - b + 1);
}

// Split one CSV record; fields may be double-quoted ("" inside quotes is a quote).
std::vector<std::string> split_csv(const std::string& line, bool& ok) {
    std::vector<std::string> out;
    std::string cur;
    bool quoted = false, was_quoted = false;
    ok = true;
    for (std::size_t i = 0; i < line.size(); ++i) {
        const char c = line[i];
        if (quoted) {
            if (c == '"') {
                if (i + 1 < line.size() && line[i + 1] == '"') { cur += '"'; ++i; }
                else quoted = false;
            } else cur += c;
        } else if (c == '"') {
            quoted = was_quoted = true;
        } else if (c == ',') {
            out.push_back(was_quoted ? cur : trim(cur));
            cur.clear();
            was_quoted = false;
        } else cur += c;
    }
    if (quoted) ok = false;
    out.push_back(was_quoted ? cur : trim(cur));
    return out;
}

double parse_number(const std::string& s) {
    if (s.empty()) return std::numeric_limits<double>::quiet_NaN();
    const char* b = s.data();
    const char* e = s.data() + s.size();
    if (*b == '+') ++b;
    double v = 0.0;
    auto [p, ec] = std::from_chars(b, e, v);
    if (ec != std::errc() || p != e) {
        if (s == "inf" || s == "+inf" || s == "Infinity") return std::numeric_limits<double>::infinity();
        if (s == "-inf" || s == "-Infinity") return -std::numeric_limits<double>::infinity();
        return std::numeric_limits<double>::quiet_NaN();
    }
    return v;
}

}  // namespace

Table read_csv(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw FitError(fmt::format("{}: cannot open file", path));
    Table t;
    t.source = path;
    std::string line;
    std::size_t lineno = 0;
    bool have_header = false;
    while (std::getline(in, line)) {
        ++lineno;
        // A UTF-8 byte-order mark (spreadsheets write one) is not part of the first column name.
        if (lineno == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
        const std::string tl = trim(line);
        if (tl.empty() || tl[0] == '#') continue;
        bool ok = true;
        auto fields = split_csv(line, ok);
        if (!ok) throw FitError(fmt::format("{}:{}: unterminated quote", path, lineno));
        if (!have_header) {
            for (auto& f : fields) {
                if (f.empty()) throw FitError(fmt::format("{}:{}: empty column name in header", path, lineno));
                if (std::find(t.columns.begin(), t.columns.end(), f) != t.columns.end())
                    throw FitError(fmt::format("{}:{}: column '{}' appears twice in the header (each column name "
                                               "once, so that --x/--y name one column)",
                                               path, lineno, f));
                t.columns.push_back(f);
            }
            have_header = true;
            continue;
        }
        if (fields.size() != t.columns.size())
            throw FitError(fmt::format("{}:{}: {} fields, header has {} columns", path, lineno, fields.size(),
                                       t.columns.size()));
        std::vector<double> row;
        row.reserve(fields.size());
        for (auto& f : fields) row.push_back(parse_number(f));
        t.rows.push_back(std::move(row));
        t.lines.push_back(lineno);
    }
    if (!have_header) throw FitError(fmt::format("{}:{}: empty file (no header line)", path, lineno));
    return t;
}

void write_csv(const std::string& path, const std::vector<std::string>& names,
               const std::vector<std::vector<double>>& columns) {
    std::ofstream out(path);
    if (!out) throw FitError(fmt::format("{}: cannot write file", path));
    for (std::size_t j = 0; j < names.size(); ++j) out << (j ? "," : "") << names[j];
    out << '\n';
    const std::size_t n = columns.empty() ? 0 : columns[0].size();
    for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t j = 0; j < columns.size(); ++j) out << (j ? "," : "") << fmt::format("{}", columns[j][i]);
        out << '\n';
    }
    if (!out) throw FitError(fmt::format("{}: write failed", path));
}

}  // namespace hca::fit
