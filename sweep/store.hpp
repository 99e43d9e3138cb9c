#pragma once
// The SQLite results store of a study (schema in docs/sweep.md). One writer at a time (an
// exclusive lock file next to the database, WAL journal, BEGIN IMMEDIATE transactions with a busy
// timeout); readers (status, export, merge) may read while a sweep writes.
#include <sqlite3.h>

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sweep/design.hpp"
#include "sweep/task.hpp"

namespace hca::sweep {

inline constexpr int kSchemaVersion = 4;  // 1: study, points, runs, outcomes, series, sessions; 2: + fits; 3: + profiles; 4: + runs.status_class, runs.derived

// A prepared statement (RAII). Bind by 1-based index; step() returns true while rows come.
class Stmt {
 public:
  Stmt(sqlite3* db, const std::string& sql);
  ~Stmt();
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;
  Stmt& bind(int i, const std::string& v);
  Stmt& bind(int i, double v);
  Stmt& bind(int i, std::int64_t v);
  Stmt& bind_null(int i);
  bool step();
  void run() { step(); reset(); }
  void reset();
  std::string text(int col) const;
  double real(int col) const;
  std::int64_t integer(int col) const;
  bool is_null(int col) const;
  int type(int col) const;  // SQLITE_INTEGER, SQLITE_FLOAT, SQLITE_TEXT, SQLITE_NULL
  int columns() const;
  std::string name(int col) const;

 private:
  sqlite3* db_;
  sqlite3_stmt* st_ = nullptr;
};

struct StoredStudy {
  std::string name, file, text_hash, design_hash;
  std::vector<std::string> columns;
};

class Store {
 public:
  enum class Mode { read, write };
  // write: creates the file and its folder, takes the writer lock, migrates the schema.
  // read: read-only (immutable where the folder is not writable); checks the file (quick_check)
  // and refuses a damaged one (InputError naming the file and what was found).
  Store(const std::string& path, Mode mode);
  ~Store();
  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;

  sqlite3* db() const { return db_; }
  const std::string& path() const { return path_; }
  void exec(const std::string& sql);
  // Whether `schema` (main, or an attached database) has a table of that name.
  bool table_exists(const std::string& schema, const std::string& table) const;
  // Whether main.<table> has the column (a store of an older schema, opened to read, may not).
  bool has_column(const std::string& table, const std::string& column) const;
  // BEGIN IMMEDIATE ... COMMIT around f (ROLLBACK if f throws).
  template <class F>
  void transaction(F&& f) {
    exec("BEGIN IMMEDIATE");
    try {
      f();
    } catch (...) {
      exec("ROLLBACK");
      throw;
    }
    exec("COMMIT");
  }

  std::optional<StoredStudy> study();
  // Fixes the design: the study row, all points (replaced), a run row per distinct run (pending
  // unless already present with the same run id).
  void write_design(const Study& st, const Design& d);
  std::map<std::string, std::string> run_statuses();  // run_id -> status
  int begin_session(const nlohmann::json& info);
  void end_session(int session);
  // Replaces a session's info (a command that reports its progress while it runs: `hca status`
  // reads the latest).
  void update_session(int session, const nlohmann::json& info);
  void mark_running(const std::vector<std::string>& run_ids, int session);
  void record(const TaskResult& r, int session, bool store_series);
  // (Re)creates the `results` view from the study's columns and the outcome names present.
  void rebuild_view();
  std::string integrity_check();

 private:
  void migrate();
  [[noreturn]] void damaged(const std::string& found) const;
  std::string path_;
  sqlite3* db_ = nullptr;
  int lock_fd_ = -1;
};

// Copies the `results` view to CSV (header = column names; numbers as %.17g; text quoted).
void export_csv(Store& store, std::ostream& out);
// Merges shard databases of one study into `out` (which may exist: it is merged too).
// Inputs whose study names (study.name) differ are refused unless `force`; a failed merge leaves
// OUT as it was and removes what it made (OUT.merging, and OUT.lock when this merge created it).
void merge_stores(const std::string& out, const std::vector<std::string>& inputs, bool force = false);
// `hca sweep --reuse SOURCE`: copies into `dst` each run of `wanted` (the runs this sweep would
// compute) that a SOURCE store holds with the same run id and the same resolved scene text (its
// output settings included), ended in class finished or not_fitted, without a fields file, and
// with a series where study `st` keeps series; not in a study that writes fields. The run's
// record is the source's (wall time, worker, provenance). Returns the count per source. A missing
// or damaged SOURCE, or dst itself, is an InputError.
std::vector<std::size_t> reuse_runs(Store& dst, const Study& st, const std::vector<std::string>& sources,
                                    const std::vector<std::string>& wanted);

std::string now_utc();
// Whether a store could be written here: its folder is writable, and the file (if it exists).
bool writable_store(const std::string& path);

}  // namespace hca::sweep
