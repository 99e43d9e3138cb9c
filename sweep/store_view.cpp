// The `results` view (one row per run, one column per swept key and per scalar outcome) and its
// CSV export.
#include <fmt/format.h>

#include <ostream>
#include <set>

#include "sweep/store.hpp"

namespace hca::sweep {

namespace {

std::string quote_id(const std::string& s) {
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}
std::string quote_str(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("''") : std::string(1, c);
  return q + "'";
}

}  // namespace

void Store::rebuild_view() {
  const auto st = study();
  std::vector<std::string> columns = st ? st->columns : std::vector<std::string>{};
  std::vector<std::string> outcomes;
  {
    Stmt s(db_, "SELECT DISTINCT name FROM outcomes ORDER BY name");
    while (s.step()) outcomes.push_back(s.text(0));
  }
  std::set<std::string> taken{"point", "run_id", "status", "message", "status_class"};
  std::string sql = "CREATE VIEW results AS SELECT p.idx AS point, r.run_id AS run_id, r.status AS status";
  for (const auto& c : columns) {
    taken.insert(c);
    sql += fmt::format(",\n  json_extract(p.params, {}) AS {}", quote_str("$." + quote_id(c)), quote_id(c));
  }
  for (const auto& o : outcomes) {
    const std::string col = taken.count(o) ? "outcome." + o : o;
    sql += fmt::format(",\n  (SELECT value FROM outcomes o WHERE o.run_id = r.run_id AND o.name = {}) AS {}",
                       quote_str(o), quote_id(col));
  }
  sql += ",\n  r.message AS message";
  // last, so that the columns before keep their places in an export (engine/protocol.hpp)
  sql += ",\n  r.status_class AS status_class";
  sql += "\nFROM (SELECT MIN(idx) AS idx, run_id, params FROM points GROUP BY run_id) p"
         "\nJOIN runs r ON r.run_id = p.run_id ORDER BY p.idx";
  transaction([&] {
    exec("DROP VIEW IF EXISTS results");
    exec(sql);
  });
}

void export_csv(Store& store, std::ostream& out) {
  Stmt s(store.db(), "SELECT * FROM results");
  const int n = s.columns();
  auto cell = [](const std::string& t) {
    if (t.find_first_of(",\"\n") == std::string::npos) return t;
    std::string q = "\"";
    for (char c : t) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  };
  for (int c = 0; c < n; ++c) out << (c ? "," : "") << cell(s.name(c));
  out << "\n";
  while (s.step()) {
    for (int c = 0; c < n; ++c) {
      if (c) out << ",";
      switch (s.type(c)) {
        case SQLITE_NULL: break;
        case SQLITE_INTEGER: out << s.integer(c); break;
        case SQLITE_FLOAT: out << fmt::format("{:.17g}", s.real(c)); break;
        default: out << cell(s.text(c));
      }
    }
    out << "\n";
  }
}

}  // namespace hca::sweep
