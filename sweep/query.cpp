// The read-only queries of a study's store (sweep/query.hpp): the `results` view, the runs with
// their resolved scenes, status counts, totals, failures, scene-key extremes, profiles, outcomes
// and series.
#include "sweep/query.hpp"

#include <cmath>
#include <limits>

namespace hca::sweep {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Cell cell_of(const Stmt& s, int c) {
  switch (s.type(c)) {
    case SQLITE_INTEGER: return {s.integer(c)};
    case SQLITE_FLOAT: return {s.real(c)};
    case SQLITE_TEXT: return {s.text(c)};
    default: return {};  // NULL (and a BLOB, which the store never writes)
  }
}

const char* where_status(RunSelection which) { return which == RunSelection::ok ? " WHERE status = 'ok'" : ""; }

}  // namespace

double Cell::number() const {
  if (const auto* i = std::get_if<std::int64_t>(&value)) return static_cast<double>(*i);
  if (const auto* d = std::get_if<double>(&value)) return *d;
  return kNaN;
}

std::int64_t Cell::integer() const {
  if (const auto* i = std::get_if<std::int64_t>(&value)) return *i;
  if (const auto* d = std::get_if<double>(&value)) return static_cast<std::int64_t>(*d);
  return 0;
}

const std::string& Cell::text() const {
  static const std::string empty;
  const auto* t = std::get_if<std::string>(&value);
  return t ? *t : empty;
}

ResultsView results_view(const Store& store, RunSelection which) {
  ResultsView v;
  Stmt s(store.db(), std::string("SELECT * FROM results") + where_status(which) + " ORDER BY point");
  const int n = s.columns();
  for (int c = 0; c < n; ++c) v.columns.push_back(s.name(c));
  while (s.step()) {
    std::vector<Cell> row;
    row.reserve(n);
    for (int c = 0; c < n; ++c) row.push_back(cell_of(s, c));
    v.rows.push_back(std::move(row));
  }
  return v;
}

std::vector<StoredRun> study_runs(const Store& store, RunSelection which) {
  std::vector<StoredRun> out;
  Stmt s(store.db(), std::string("SELECT r.point, r.run_id, r.status, r.message, runs.scene FROM results r "
                                 "JOIN runs ON runs.run_id = r.run_id") +
                         (which == RunSelection::ok ? " WHERE r.status = 'ok'" : "") + " ORDER BY r.point");
  while (s.step()) {
    StoredRun r;
    r.point = s.integer(0);
    r.run_id = s.text(1);
    r.status = s.text(2);
    r.message = s.text(3);
    r.scene = nlohmann::json::parse(s.text(4), nullptr, false);
    if (r.scene.is_object())
      if (const auto k = r.scene.find("scene.kind"); k != r.scene.end() && k->is_string())
        r.kind = k->get<std::string>();
    out.push_back(std::move(r));
  }
  return out;
}

std::map<std::string, std::int64_t> status_counts(const Store& store) {
  std::map<std::string, std::int64_t> m;
  Stmt s(store.db(), "SELECT status, COUNT(*) FROM results GROUP BY status");
  while (s.step()) m[s.text(0)] = s.integer(1);
  return m;
}

RunTotals ok_run_totals(const Store& store) {
  RunTotals t;
  Stmt s(store.db(),
         "SELECT SUM(wall_s), (julianday(MAX(finished_at)) - julianday(MIN(started_at))) * 86400, "
         "MAX(model_version), MAX(code_version) FROM runs WHERE status = 'ok'");
  if (s.step()) {
    t.wall_s_sum = s.is_null(0) ? 0 : s.real(0);
    t.span_s = s.is_null(1) ? 0 : s.real(1);
    if (!s.is_null(2)) t.model_version = s.text(2);
    if (!s.is_null(3)) t.code_version = s.text(3);
  }
  return t;
}

std::int64_t session_count(const Store& store) {
  Stmt s(store.db(), "SELECT COUNT(*) FROM sessions");
  return s.step() ? s.integer(0) : 0;
}

std::vector<FailureGroup> failure_groups(const Store& store) {
  std::vector<FailureGroup> out;
  Stmt s(store.db(), "SELECT status, message, COUNT(*), MIN(point), MAX(point) FROM results "
                     "WHERE status NOT IN ('ok', 'pending', 'running') GROUP BY status, message");
  while (s.step()) out.push_back({s.text(0), s.text(1), s.integer(2), s.integer(3), s.integer(4)});
  return out;
}

KeyExtremes scene_key_extremes(const Store& store, const std::string& key, std::optional<double> absent,
                               std::optional<std::string> kind) {
  Stmt s(store.db(), "SELECT MIN(COALESCE(json_extract(scene, ?1), ?2)), MAX(COALESCE(json_extract(scene, ?1), ?2)) "
                     "FROM runs WHERE status = 'ok' AND (?3 IS NULL OR json_extract(scene, '$.\"scene.kind\"') = ?3)");
  s.bind(1, "$.\"" + key + "\"");
  if (absent) s.bind(2, *absent);
  else s.bind_null(2);
  if (kind) s.bind(3, *kind);
  else s.bind_null(3);
  KeyExtremes e;
  if (s.step()) {
    if (!s.is_null(0)) e.min = s.real(0);
    if (!s.is_null(1)) e.max = s.real(1);
  }
  return e;
}

std::vector<StoredProfile> run_profiles(const Store& store, const std::string& run_id) {
  std::map<std::string, StoredProfile> m;
  Stmt s(store.db(), "SELECT label, strain, position, pore_pressure, sigma_mean, stress, coordinate FROM profiles "
                     "WHERE run_id = ?1 ORDER BY label, idx");
  s.bind(1, run_id);
  while (s.step()) {
    StoredProfile& p = m[s.text(0)];
    p.label = s.text(0);
    p.strain = s.real(1);
    p.stress = s.real(5);
    p.coordinate = s.text(6);
    p.position.push_back(s.real(2));
    p.pore_pressure.push_back(s.real(3));
    p.sigma_mean.push_back(s.real(4));
  }
  std::vector<StoredProfile> v;
  for (auto& [label, p] : m) v.push_back(std::move(p));
  return v;
}

std::optional<std::string> run_at_point(const Store& store, std::int64_t point) {
  Stmt s(store.db(), "SELECT run_id FROM points WHERE idx = ?1");
  s.bind(1, point);
  if (!s.step()) return std::nullopt;
  return s.text(0);
}

std::map<std::string, double> run_outcomes(const Store& store, const std::string& run_id) {
  std::map<std::string, double> m;
  Stmt s(store.db(), "SELECT name, value FROM outcomes WHERE run_id = ?1 ORDER BY name");
  s.bind(1, run_id);
  while (s.step()) m[s.text(0)] = s.is_null(1) ? kNaN : s.real(1);
  return m;
}

std::map<std::string, std::vector<double>> run_series(const Store& store, const std::string& run_id) {
  std::map<std::string, std::vector<double>> m;
  Stmt s(store.db(), "SELECT name, value FROM series WHERE run_id = ?1 ORDER BY name, idx");
  s.bind(1, run_id);
  while (s.step()) m[s.text(0)].push_back(s.is_null(1) ? kNaN : s.real(1));
  return m;
}

}  // namespace hca::sweep
