// SQLite store: connection, writer lock, schema and migrations, design, sessions, run records.
#include "sweep/store.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include <cassert>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <stdexcept>

namespace hca::sweep {

namespace {

[[noreturn]] void sql_fail(sqlite3* db, const std::string& what) {
  throw std::runtime_error(fmt::format("results store: {}: {}", what, db ? sqlite3_errmsg(db) : "?"));
}

// Schema migrations: kMigrations[v] brings a database from user_version v to v + 1.
const std::vector<std::string> kMigrations = {
    R"sql(
CREATE TABLE study (
  id INTEGER PRIMARY KEY CHECK (id = 1),
  name TEXT NOT NULL, file TEXT NOT NULL, text TEXT NOT NULL, text_hash TEXT NOT NULL,
  design_hash TEXT NOT NULL, columns TEXT NOT NULL, settings TEXT NOT NULL,
  created_at TEXT NOT NULL, updated_at TEXT NOT NULL);
CREATE TABLE points (
  idx INTEGER PRIMARY KEY, run_id TEXT NOT NULL, params TEXT NOT NULL);
CREATE INDEX points_run_id ON points(run_id);
CREATE TABLE runs (
  run_id TEXT PRIMARY KEY, scene TEXT NOT NULL, status TEXT NOT NULL DEFAULT 'pending',
  message TEXT, wall_s REAL, attempts INTEGER NOT NULL DEFAULT 0, session INTEGER,
  started_at TEXT, finished_at TEXT, worker TEXT, threads INTEGER,
  code_version TEXT, model_version TEXT, host TEXT, provenance TEXT,
  failed_outcomes TEXT, fields_file TEXT);
CREATE TABLE outcomes (
  run_id TEXT NOT NULL, name TEXT NOT NULL, value REAL,
  PRIMARY KEY (run_id, name)) WITHOUT ROWID;
CREATE TABLE series (
  run_id TEXT NOT NULL, name TEXT NOT NULL, idx INTEGER NOT NULL, value REAL,
  PRIMARY KEY (run_id, name, idx)) WITHOUT ROWID;
CREATE TABLE sessions (
  id INTEGER PRIMARY KEY, started_at TEXT NOT NULL, finished_at TEXT, info TEXT NOT NULL);
)sql",
    // 1 -> 2: fits of strength laws to the study's runs (`hca fit STUDY.toml`; sweep/fits.hpp).
    R"sql(
CREATE TABLE fits (
  id INTEGER PRIMARY KEY, created_at TEXT NOT NULL, law TEXT NOT NULL,
  x_column TEXT NOT NULL, y_column TEXT NOT NULL, sigma_column TEXT NOT NULL DEFAULT '',
  selection TEXT NOT NULL, parameters TEXT NOT NULL, quality TEXT NOT NULL,
  constrained INTEGER NOT NULL, warnings TEXT NOT NULL, n_points INTEGER NOT NULL,
  design_hash TEXT NOT NULL, code_version TEXT NOT NULL, json_file TEXT, result TEXT NOT NULL);
)sql",
    // 2 -> 3: probe profiles of each finished run (pore pressure and mean stress along the
    // protocol's probe line: the uniaxial mid-height row against x, the shear rows against y), so
    // that profile figures can be drawn from the store alone.
    R"sql(
CREATE TABLE IF NOT EXISTS profiles (
  run_id TEXT NOT NULL, label TEXT NOT NULL, idx INTEGER NOT NULL, strain REAL, stress REAL,
  coordinate TEXT NOT NULL, position REAL, pore_pressure REAL, sigma_mean REAL,
  PRIMARY KEY (run_id, label, idx)) WITHOUT ROWID;
)sql",
    // 3 -> 4: the class of each run's status (finished, not_fitted, failed: engine/protocol.hpp),
    // so that scripts read a status by its class (filled for the stored runs by migrate()); and
    // the run's derived numerics (summary.json "derived": dt, the stage list, the layout), NULL for
    // runs recorded before.
    R"sql(
ALTER TABLE runs ADD COLUMN status_class TEXT;
ALTER TABLE runs ADD COLUMN derived TEXT;
)sql",
};
constexpr std::size_t kStatusClassVersion = 4;  // the schema version that has runs.status_class

// A file: URI for sqlite3_open_v2 (SQLITE_OPEN_URI): characters that end or escape a path are
// percent-encoded.
std::string file_uri(const std::string& path, const std::string& query) {
  std::string u = "file:";
  for (const unsigned char c : path) {
    if (c == '%' || c == '?' || c == '#' || c < 0x20 || c >= 0x7f) u += fmt::format("%{:02X}", unsigned(c));
    else u += char(c);
  }
  return u + "?" + query;
}

std::string dir_of(const std::string& path) {
  const auto d = std::filesystem::path(path).parent_path();
  return d.empty() ? std::string(".") : d.string();
}

}  // namespace

bool writable_store(const std::string& path) {
  return ::access(dir_of(path).c_str(), W_OK) == 0 &&
         (!std::filesystem::exists(path) || ::access(path.c_str(), W_OK) == 0);
}

std::string now_utc() {
  const auto t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string status_class_sql(const std::string& column) {
  std::string sql = "CASE " + column;
  for (const StatusSpec& st : run_statuses())
    sql += fmt::format(" WHEN '{}' THEN '{}'", st.name, status_class_name(st.cls));
  return sql + " ELSE NULL END";
}

std::string status_rank_sql(const std::string& column) {
  std::string sql = "CASE " + column;
  for (const StatusSpec& st : run_statuses())
    sql += fmt::format(" WHEN '{}' THEN {}", st.name, st.cls == StatusClass::failed ? 2 : 3);
  return sql + " WHEN 'running' THEN 1 ELSE 0 END";
}

std::string statuses_sql(StatusClass c) {
  std::string sql;
  for (const auto& name : statuses_of(c)) sql += fmt::format("{}'{}'", sql.empty() ? "(" : ", ", name);
  return sql.empty() ? "('')" : sql + ")";
}

// ---- Stmt ----
Stmt::Stmt(sqlite3* db, const std::string& sql) : db_(db) {
  if (sqlite3_prepare_v2(db, sql.c_str(), int(sql.size()), &st_, nullptr) != SQLITE_OK)
    sql_fail(db, "prepare \"" + sql.substr(0, 60) + "\"");
}
Stmt::~Stmt() { sqlite3_finalize(st_); }
Stmt& Stmt::bind(int i, const std::string& v) {
  sqlite3_bind_text(st_, i, v.c_str(), int(v.size()), SQLITE_TRANSIENT);
  return *this;
}
Stmt& Stmt::bind(int i, double v) {
  sqlite3_bind_double(st_, i, v);
  return *this;
}
Stmt& Stmt::bind(int i, std::int64_t v) {
  sqlite3_bind_int64(st_, i, v);
  return *this;
}
Stmt& Stmt::bind_null(int i) {
  sqlite3_bind_null(st_, i);
  return *this;
}
bool Stmt::step() {
  const int rc = sqlite3_step(st_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  sql_fail(db_, "step");
}
void Stmt::reset() {
  sqlite3_reset(st_);
  sqlite3_clear_bindings(st_);
}
std::string Stmt::text(int c) const {
  const auto* p = sqlite3_column_text(st_, c);
  return p ? reinterpret_cast<const char*>(p) : "";
}
double Stmt::real(int c) const { return sqlite3_column_double(st_, c); }
std::int64_t Stmt::integer(int c) const { return sqlite3_column_int64(st_, c); }
bool Stmt::is_null(int c) const { return sqlite3_column_type(st_, c) == SQLITE_NULL; }
int Stmt::type(int c) const { return sqlite3_column_type(st_, c); }
int Stmt::columns() const { return sqlite3_column_count(st_); }
std::string Stmt::name(int c) const { return sqlite3_column_name(st_, c); }

// ---- Store ----
Store::Store(const std::string& path, Mode mode) : path_(path) {
  if (mode == Mode::write) {
    const auto dir = std::filesystem::path(path).parent_path();
    if (!dir.empty()) std::filesystem::create_directories(dir);
    const std::string lock = path + ".lock";
    lock_fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (lock_fd_ < 0) throw std::runtime_error("results store: cannot create " + lock);
    if (flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
      ::close(lock_fd_);
      lock_fd_ = -1;
      throw std::runtime_error("results store " + path +
                               ": another hca process is writing it (lock " + lock + " is held)");
    }
  } else if (!std::filesystem::exists(path)) {
    throw InputError(SourceLoc{path, 0, 0}, "", "", "no such results store: the file does not exist",
                     "the store of a study that has been swept (run `hca sweep STUDY.toml` first), or the right "
                     "store with --db PATH");
  } else if (std::filesystem::is_regular_file(path) && std::filesystem::file_size(path) == 0) {
    throw InputError(SourceLoc{path, 0, 0}, "", "",
                     "the results store is an empty file (0 bytes): no sweep has written it (a copy or "
                     "download that failed, or a file made by hand)",
                     "delete it and run `hca sweep STUDY.toml` (it resumes from nothing), or give the right "
                     "store with --db PATH");
  }
  if (mode == Mode::write) {
    if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX,
                        nullptr) != SQLITE_OK)
      sql_fail(db_, "open " + path);
  } else {
    // Readers never write: mode=ro. A WAL database's readers create and update PATH-wal and
    // PATH-shm next to it; where that folder (or the file) is not writable no writer can be at
    // work, and the store is opened immutable (no lock, no -shm). A leftover write-ahead log
    // with changes not yet in the file would then be missed: refused, not read short.
    std::string query = "mode=ro";
    if (!writable_store(path)) {
      std::error_code ec;
      const auto wal = std::filesystem::file_size(path + "-wal", ec);
      if (!ec && wal > 0)
        throw InputError(SourceLoc{path, 0, 0}, "", "",
                         fmt::format("the store is read-only here (its folder {} or the file is not writable) and "
                                     "its write-ahead log {}-wal holds {} bytes of changes not yet in the file",
                                     dir_of(path), path, wal),
                         "open it once where it is writable (any `hca status` checkpoints it), or copy the "
                         "store together with its -wal file to a writable folder");
      query += "&immutable=1";
    }
    if (sqlite3_open_v2(file_uri(path, query).c_str(), &db_,
                        SQLITE_OPEN_READONLY | SQLITE_OPEN_URI | SQLITE_OPEN_NOMUTEX, nullptr) != SQLITE_OK)
      sql_fail(db_, "open " + path + " (read-only)");
  }
  sqlite3_busy_timeout(db_, 30000);
  if (mode == Mode::write) {
    exec("PRAGMA journal_mode=WAL");
    exec("PRAGMA synchronous=NORMAL");
    exec("PRAGMA foreign_keys=ON");
    migrate();
  } else {
    // Readers accept every version from 1 up: later migrations only add tables (v2: fits).
    std::int64_t version = 0;
    try {
      Stmt v(db_, "PRAGMA user_version");
      v.step();
      version = v.integer(0);
    } catch (const std::runtime_error&) {
      const std::string why = sqlite3_errmsg(db_);
      const int code = sqlite3_errcode(db_) & 0xff;
      sqlite3_close(db_);
      db_ = nullptr;
      if (code == SQLITE_CORRUPT) damaged(why);
      throw InputError(SourceLoc{path, 0, 0}, "", "", "not a results store: " + why,
                       "the study.sqlite that `hca sweep` writes (results/<study>/study.sqlite), or --db PATH");
    }
    if (version == 0) {
      sqlite3_close(db_);
      db_ = nullptr;
      throw InputError(SourceLoc{path, 0, 0}, "", "", "an SQLite database, but not a results store of hca (no schema)",
                       "the study.sqlite that `hca sweep` writes (results/<study>/study.sqlite), or --db PATH");
    }
    Stmt v(db_, "PRAGMA user_version");
    v.step();
    if (v.integer(0) < 1 || v.integer(0) > kSchemaVersion)
      throw std::runtime_error(fmt::format("results store {}: schema version {} (this hca reads 1 to {}; "
                                           "open it once with `hca sweep` to migrate)",
                                           path, v.integer(0), kSchemaVersion));
    // Overwritten or truncated pages would otherwise be read without a word (or as wrong numbers):
    // every reader checks the file's structure first (cost: docs/sweep.md, "A damaged store").
    std::string found;
    try {
      Stmt q(db_, "PRAGMA quick_check(20)");
      while (q.step()) found += (found.empty() ? "" : "; ") + q.text(0);
    } catch (const std::runtime_error&) {
      found = sqlite3_errmsg(db_);
    }
    if (found != "ok") {
      sqlite3_close(db_);
      db_ = nullptr;
      damaged(found);
    }
  }
}

void Store::damaged(const std::string& found) const {
  throw InputError(SourceLoc{path_, 0, 0}, "", "",
                   "the results store is damaged (its pages were overwritten or cut short); SQLite's quick_check "
                   "found: " + found,
                   "restore the file from a copy; or keep what is readable with `sqlite3 " + path_ +
                       " .recover` into a new file; or run the sweep again into a new --db");
}

Store::~Store() {
  if (db_) sqlite3_close(db_);
  if (lock_fd_ >= 0) ::close(lock_fd_);
}

bool Store::has_column(const std::string& table, const std::string& column) const {
  Stmt q(db_, "SELECT COUNT(*) FROM pragma_table_info(?1) WHERE name = ?2");
  q.bind(1, table).bind(2, column);
  q.step();
  return q.integer(0) > 0;
}

bool Store::table_exists(const std::string& schema, const std::string& table) const {
  Stmt q(db_, "SELECT COUNT(*) FROM " + schema + ".sqlite_master WHERE type = 'table' AND name = ?1");
  q.bind(1, table);
  q.step();
  return q.integer(0) > 0;
}

void Store::exec(const std::string& sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    std::string m = err ? err : "?";
    sqlite3_free(err);
    throw std::runtime_error("results store " + path_ + ": " + m + " in \"" + sql.substr(0, 80) + "\"");
  }
}

void Store::migrate() {
  static_assert(kStatusClassVersion <= std::size_t(kSchemaVersion));
  assert(kMigrations.size() == std::size_t(kSchemaVersion));
  Stmt v(db_, "PRAGMA user_version");
  v.step();
  const auto have = v.integer(0);
  v.reset();
  if (have > std::int64_t(kMigrations.size()))
    throw std::runtime_error(fmt::format("results store {}: schema version {} is newer than this hca ({})",
                                         path_, have, kMigrations.size()));
  for (auto ver = std::size_t(have); ver < kMigrations.size(); ++ver) {
    transaction([&] {
      exec(kMigrations[ver]);
      if (ver + 1 == kStatusClassVersion) exec("UPDATE runs SET status_class = " + status_class_sql("status"));
      exec(fmt::format("PRAGMA user_version = {}", ver + 1));
    });
  }
}

std::optional<StoredStudy> Store::study() {
  Stmt s(db_, "SELECT name, file, text_hash, design_hash, columns FROM study WHERE id = 1");
  if (!s.step()) return std::nullopt;
  StoredStudy r{s.text(0), s.text(1), s.text(2), s.text(3), {}};
  r.columns = nlohmann::json::parse(s.text(4)).get<std::vector<std::string>>();
  return r;
}

void Store::write_design(const Study& st, const Design& d) {
  const nlohmann::json settings = {{"policy", st.policy},
                                   {"retries", st.retries},
                                   {"snapshot_strains", st.snapshot_strains},
                                   {"fields", st.fields},
                                   {"series", st.series},
                                   {"base_file", st.base_file},
                                   {"description", st.description}};
  transaction([&] {
    Stmt up(db_, R"(INSERT INTO study (id, name, file, text, text_hash, design_hash, columns, settings,
                      created_at, updated_at) VALUES (1, ?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?8)
                    ON CONFLICT(id) DO UPDATE SET name = ?1, file = ?2, text = ?3, text_hash = ?4,
                      design_hash = ?5, columns = ?6, settings = ?7, updated_at = ?8)");
    up.bind(1, st.name).bind(2, st.file).bind(3, st.text).bind(4, sha256_hex(st.text))
        .bind(5, d.hash).bind(6, nlohmann::json(d.columns).dump()).bind(7, settings.dump())
        .bind(8, now_utc());
    up.run();
    exec("DELETE FROM points");
    Stmt pt(db_, "INSERT INTO points (idx, run_id, params) VALUES (?1, ?2, ?3)");
    for (const auto& p : d.points) {
      pt.bind(1, std::int64_t(p.index)).bind(2, p.run_id).bind(3, p.values.dump());
      pt.run();
    }
    Stmt run(db_, "INSERT OR IGNORE INTO runs (run_id, scene) VALUES (?1, ?2)");
    for (std::size_t i : d.run_points) {
      run.bind(1, d.points[i].run_id).bind(2, d.points[i].scene.resolved.dump());
      run.run();
    }
    // Runs of an earlier design that no point refers to any more are dropped with their data.
    exec("DELETE FROM outcomes WHERE run_id NOT IN (SELECT run_id FROM points)");
    exec("DELETE FROM series WHERE run_id NOT IN (SELECT run_id FROM points)");
    exec("DELETE FROM profiles WHERE run_id NOT IN (SELECT run_id FROM points)");
    exec("DELETE FROM runs WHERE run_id NOT IN (SELECT run_id FROM points)");
  });
}

std::map<std::string, std::string> Store::run_statuses() {
  std::map<std::string, std::string> m;
  Stmt s(db_, "SELECT run_id, status FROM runs");
  while (s.step()) m[s.text(0)] = s.text(1);
  return m;
}

int Store::begin_session(const nlohmann::json& info) {
  int id = 0;
  transaction([&] {
    Stmt s(db_, "INSERT INTO sessions (started_at, info) VALUES (?1, ?2)");
    s.bind(1, now_utc()).bind(2, info.dump());
    s.run();
    id = int(sqlite3_last_insert_rowid(db_));
  });
  return id;
}

void Store::update_session(int session, const nlohmann::json& info) {
  transaction([&] {
    Stmt s(db_, "UPDATE sessions SET info = ?1 WHERE id = ?2");
    s.bind(1, info.dump()).bind(2, std::int64_t(session));
    s.run();
  });
}

void Store::end_session(int session) {
  transaction([&] {
    Stmt s(db_, "UPDATE sessions SET finished_at = ?1 WHERE id = ?2");
    s.bind(1, now_utc()).bind(2, std::int64_t(session));
    s.run();
  });
}

void Store::mark_running(const std::vector<std::string>& ids, int session) {
  transaction([&] {
    Stmt s(db_, "UPDATE runs SET status = 'running', status_class = NULL, started_at = ?1, session = ?2 WHERE run_id = ?3");
    for (const auto& id : ids) {
      s.bind(1, now_utc()).bind(2, std::int64_t(session)).bind(3, id);
      s.run();
    }
  });
}

void Store::record(const TaskResult& r, int session, bool store_series) {
  const bool good = is_finished(r.status);
  transaction([&] {
    {
      Stmt del(db_, "DELETE FROM outcomes WHERE run_id = ?1");
      del.bind(1, r.task.run_id);
      del.run();
      Stmt dels(db_, "DELETE FROM series WHERE run_id = ?1");
      dels.bind(1, r.task.run_id);
      dels.run();
      Stmt delp(db_, "DELETE FROM profiles WHERE run_id = ?1");
      delp.bind(1, r.task.run_id);
      delp.run();
    }
    if (good) {
      // Only a finished run's outcomes are results; a failed run keeps them as diagnostics in
      // runs.failed_outcomes, so no partial value ever appears in the results view.
      Stmt o(db_, "INSERT INTO outcomes (run_id, name, value) VALUES (?1, ?2, ?3)");
      for (const auto& [name, v] : r.outcomes.items()) {
        if (v.is_string()) continue;  // status, stop_reason: in runs
        o.bind(1, r.task.run_id).bind(2, name);
        if (v.is_number()) o.bind(3, v.get<double>());
        else if (v.is_boolean()) o.bind(3, v.get<bool>() ? 1.0 : 0.0);
        else o.bind_null(3);
        o.run();
      }
      {
        Stmt pr(db_, R"(INSERT INTO profiles (run_id, label, idx, strain, stress, coordinate, position,
                                              pore_pressure, sigma_mean)
                        VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9))");
        for (const auto& p : r.profiles)
          for (std::size_t k = 0; k < p.x.size(); ++k) {
            pr.bind(1, r.task.run_id).bind(2, p.label).bind(3, std::int64_t(k)).bind(4, p.strain)
                .bind(5, p.stress).bind(6, p.coordinate).bind(7, p.x[k]).bind(8, p.pressure[k])
                .bind(9, p.mean[k]);
            pr.run();
          }
      }
      if (store_series) {
        Stmt s(db_, "INSERT INTO series (run_id, name, idx, value) VALUES (?1, ?2, ?3, ?4)");
        for (std::size_t row = 0; row < r.series.rows.size(); ++row)
          for (std::size_t c = 0; c < r.series.columns.size() && c < r.series.rows[row].size(); ++c) {
            s.bind(1, r.task.run_id).bind(2, r.series.columns[c]).bind(3, std::int64_t(row));
            const double v = r.series.rows[row][c];
            if (std::isfinite(v)) s.bind(4, v);
            else s.bind_null(4);
            s.run();
          }
      }
    }
    Stmt u(db_, R"(UPDATE runs SET status = ?1, message = ?2, wall_s = ?3, attempts = ?4,
                     session = ?5, finished_at = ?6, worker = ?7, threads = 1, code_version = ?8,
                     model_version = ?9, host = ?10, provenance = ?11, failed_outcomes = ?12,
                     fields_file = ?13, status_class = ?15, derived = ?16 WHERE run_id = ?14)");
    const auto& pv = r.provenance;
    auto str = [&](const char* k) { return pv.contains(k) ? pv[k].get<std::string>() : std::string(); };
    u.bind(1, r.status).bind(2, r.message).bind(3, r.wall_s).bind(4, std::int64_t(r.task.attempt))
        .bind(5, std::int64_t(session)).bind(6, now_utc()).bind(7, r.worker)
        .bind(8, str("code_version")).bind(9, str("model_version")).bind(10, str("host"))
        .bind(11, pv.dump());
    if (good) u.bind_null(12);
    else u.bind(12, r.outcomes.dump());
    if (r.fields_file.empty() || !good) u.bind_null(13);
    else u.bind(13, r.fields_file);
    u.bind(14, r.task.run_id);
    if (const auto c = status_class(r.status)) u.bind(15, std::string(status_class_name(*c)));
    else u.bind_null(15);
    u.bind(16, r.derived.dump());
    u.run();
  });
}

std::string Store::integrity_check() {
  Stmt s(db_, "PRAGMA integrity_check");
  std::string out;
  while (s.step()) out += (out.empty() ? "" : "; ") + s.text(0);
  return out;
}

}  // namespace hca::sweep
