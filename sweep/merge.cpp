// `hca merge`: union of shard databases of one study. Per run the best record wins
// (finished > failed > running > pending); equal ranks keep what `out` already has.
#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <set>
#include <stdexcept>

#include "engine/params.hpp"
#include "sweep/store.hpp"
#include "sweep/study.hpp"

namespace hca::sweep {

namespace {

void remove_store_files(const std::string& path) {
  std::error_code ec;
  for (const char* suffix : {"", "-wal", "-shm", "-journal", ".lock"}) std::filesystem::remove(path + suffix, ec);
}

// Folds a leftover write-ahead log into OUT (a writer that was killed leaves one): the file that
// replaces OUT must not meet a log of the old one.
void checkpoint(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::file_size(path + "-wal", ec) == 0 || ec) return;
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr) != SQLITE_OK ||
      sqlite3_exec(db, "PRAGMA wal_checkpoint(TRUNCATE)", nullptr, nullptr, nullptr) != SQLITE_OK) {
    const std::string why = db ? sqlite3_errmsg(db) : "?";
    sqlite3_close(db);
    throw std::runtime_error("merge: cannot checkpoint " + path + ": " + why);
  }
  sqlite3_close(db);
}

// A page-by-page copy of a store (sqlite3_backup): what OUT holds before the merge.
void copy_store(const std::string& from, const std::string& to) {
  sqlite3 *src = nullptr, *dst = nullptr;
  auto fail = [&](sqlite3* db, const std::string& what) {
    const std::string why = db ? sqlite3_errmsg(db) : "?";
    sqlite3_close(src);
    sqlite3_close(dst);
    throw std::runtime_error("merge: " + what + ": " + why);
  };
  if (sqlite3_open_v2(from.c_str(), &src, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) fail(src, "open " + from);
  if (sqlite3_open_v2(to.c_str(), &dst, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) != SQLITE_OK)
    fail(dst, "create " + to);
  sqlite3_backup* b = sqlite3_backup_init(dst, "main", src, "main");
  if (!b) fail(dst, "copy " + from);
  const int rc = sqlite3_backup_step(b, -1);
  sqlite3_backup_finish(b);
  if (rc != SQLITE_DONE) fail(dst, "copy " + from + " to " + to);
  sqlite3_close(src);
  sqlite3_close(dst);
}

void merge_into(Store& dst, const std::string& out, const std::vector<std::string>& inputs, bool force);

// Replaces main's records of the runs listed in TABLE (a one-column table of run ids) by those of
// the attached store `src`: the run row, its outcomes, profiles and (with `series`) its series.
void copy_runs(Store& dst, const std::string& table, bool series) {
  const std::string in = "run_id IN (SELECT run_id FROM " + table + ")";
  for (const char* t : {"outcomes", "series", "profiles", "runs"})
    dst.exec(fmt::format("DELETE FROM main.{} WHERE {}", t, in));
  // runs by the input's own columns (a store before schema 4 has no status_class), whose class
  // is then set from the status
  std::string run_columns;
  {
    Stmt q(dst.db(), "SELECT name FROM pragma_table_info('runs', 'src') WHERE name != 'status_class'");
    while (q.step()) run_columns += (run_columns.empty() ? "" : ", ") + q.text(0);
  }
  dst.exec(fmt::format("INSERT INTO main.runs ({0}) SELECT {0} FROM src.runs WHERE {1}", run_columns, in));
  dst.exec("UPDATE main.runs SET status_class = " + status_class_sql("status") + " WHERE " + in);
  dst.exec("INSERT INTO main.outcomes SELECT * FROM src.outcomes WHERE " + in);
  if (series) dst.exec("INSERT INTO main.series SELECT * FROM src.series WHERE " + in);
  // a store written before schema 3 has no profiles table
  if (dst.table_exists("src", "profiles")) dst.exec("INSERT INTO main.profiles SELECT * FROM src.profiles WHERE " + in);
}


}  // namespace

// A merge writes a copy of OUT (OUT.merging, next to it) and renames it over OUT only when every
// input merged: a merge that fails, or is killed, leaves OUT as it was.
void merge_stores(const std::string& out, const std::vector<std::string>& inputs, bool force) {
  for (const auto& in : inputs) {
    if (!std::filesystem::exists(in))  // a missing store is bad input (exit 2)
      throw InputError(SourceLoc{in, 0, 0}, "", "", "no such results store: the merge input does not exist",
                       "the shard stores to merge, e.g. results/<study>/shard-*-of-<n>.sqlite");
    if (std::filesystem::exists(out) && std::filesystem::equivalent(in, out))
      throw std::runtime_error("merge: input " + in + " is the output");
  }
  // Every input is checked (schema version, quick_check) before anything is written.
  for (const auto& in : inputs) Store check(in, Store::Mode::read);
  const auto dir = std::filesystem::path(out).parent_path();
  if (!dir.empty()) std::filesystem::create_directories(dir);
  // OUT's writer lock, held to the rename: no sweep or merge writes OUT meanwhile.
  const std::string lock = out + ".lock";
  const bool lock_existed = std::filesystem::exists(lock);
  const int lock_fd = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd < 0) throw std::runtime_error("merge: cannot create " + lock);
  // A failed merge removes the lock file it created (while still holding it); one that was there
  // before (a sweep's, another merge's) stays.
  struct Unlock {
    int fd;
    std::string path;
    bool remove = false;
    ~Unlock() {
      if (remove) ::unlink(path.c_str());
      ::close(fd);
    }
  } unlock{lock_fd, lock};
  if (flock(lock_fd, LOCK_EX | LOCK_NB) != 0)
    throw std::runtime_error("merge: " + out + ": another hca process is writing it (lock " + lock + " is held)");
  const std::string tmp = out + ".merging";
  remove_store_files(tmp);  // left by a merge that was killed
  try {
    if (std::filesystem::exists(out)) {
      { Store check(out, Store::Mode::read); }
      checkpoint(out);
      copy_store(out, tmp);
    }
    {
      Store dst(tmp, Store::Mode::write);
      merge_into(dst, out, inputs, force);
    }  // closed: its log is folded in and removed
    std::filesystem::rename(tmp, out);
  } catch (...) {
    remove_store_files(tmp);
    unlock.remove = !lock_existed;
    throw;
  }
  remove_store_files(tmp);  // OUT.merging.lock
}

namespace {

void merge_into(Store& dst, const std::string& out, const std::vector<std::string>& inputs, bool force) {
  auto rank = [](const char* schema) { return status_rank_sql(std::string(schema) + ".status"); };
  for (const auto& in : inputs) {
    Stmt att(dst.db(), "ATTACH DATABASE ?1 AS src");
    att.bind(1, in);
    att.run();
    try {
      std::string src_hash, src_name;
      {
        Stmt s(dst.db(), "SELECT design_hash, name FROM src.study WHERE id = 1");
        if (!s.step()) throw std::runtime_error("merge: " + in + " holds no study");
        src_hash = s.text(0);
        src_name = s.text(1);
      }
      const auto mine = dst.study();
      // Designs of one study that grew: the one whose runs include all of the other's wins (the
      // grown design); designs where neither holds the other are of different studies.
      bool adopt_src = !mine;
      if (mine && mine->design_hash != src_hash) {
        auto ids = [&](const char* schema) {
          std::set<std::string> r;
          Stmt q(dst.db(), fmt::format("SELECT DISTINCT run_id FROM {}.points", schema));
          while (q.step()) r.insert(q.text(0));
          return r;
        };
        const auto a = ids("main"), b = ids("src");
        const bool src_grew = std::includes(b.begin(), b.end(), a.begin(), a.end());
        const bool dst_grew = std::includes(a.begin(), a.end(), b.begin(), b.end());
        if (!src_grew && !dst_grew)
          throw std::runtime_error(fmt::format(
              "merge: {} holds a different design of study '{}' (design hash {} vs {} in {}), and neither "
              "holds all runs of the other; merge only shards of one study file (a study that grew is fine)",
              in, src_name, src_hash.substr(0, 12), mine->design_hash.substr(0, 12), out));
        adopt_src = src_grew;
      }
      // Stores of studies of different names are not merged by accident.
      if (mine && mine->name != src_name) {
        if (!force)
          throw std::runtime_error(fmt::format(
              "merge: {} holds study '{}' but {} holds study '{}': stores of different studies are not merged "
              "(give --force to merge them anyway; the merged store keeps the name of the design it keeps)",
              in, src_name, std::filesystem::exists(out) ? out : inputs.front(), mine->name));
        std::cerr << fmt::format("hca merge: note: --force: merging study '{}' ({}) into study '{}'\n", src_name,
                                 in, mine->name);
      }
      dst.transaction([&] {
        if (adopt_src) {
          dst.exec("DELETE FROM main.study");
          dst.exec("DELETE FROM main.points");
          dst.exec("INSERT INTO main.study SELECT * FROM src.study");
          dst.exec("INSERT INTO main.points SELECT * FROM src.points");
        }
        dst.exec(fmt::format(
            "CREATE TEMP TABLE better AS SELECT s.run_id FROM src.runs s LEFT JOIN main.runs m "
            "ON m.run_id = s.run_id WHERE m.run_id IS NULL OR ({}) > ({})",
            rank("s"), rank("m")));
        copy_runs(dst, "temp.better", true);
        dst.exec("DROP TABLE temp.better");
      });
    } catch (...) {
      dst.exec("DETACH DATABASE src");
      throw;
    }
    dst.exec("DETACH DATABASE src");
  }
  const int session = dst.begin_session({{"command", "merge"}, {"inputs", inputs}});
  dst.end_session(session);
  dst.rebuild_view();
}

}  // namespace

}  // namespace hca::sweep

namespace hca::sweep {

// `hca sweep --reuse`: see store.hpp. The copy goes one source at a time, each in a transaction.
std::vector<std::size_t> reuse_runs(Store& dst, const Study& st, const std::vector<std::string>& sources,
                                    const std::vector<std::string>& wanted) {
  std::vector<std::size_t> counts;
  for (const auto& in : sources) {
    if (!std::filesystem::exists(in))
      throw InputError(SourceLoc{in, 0, 0}, "--reuse", in, "no such results store",
                       "a study's store written by hca sweep, e.g. results/<study>/study.sqlite");
    if (std::filesystem::equivalent(in, dst.path()))
      throw InputError(SourceLoc{in, 0, 0}, "--reuse", in, "the store to reuse from is this sweep's own store",
                       "another study's store");
    { Store check(in, Store::Mode::read); }  // schema version and quick_check before anything is read
    if (st.fields) {  // a run's HDF5 fields belong in this study's folder: every run is computed here
      counts.push_back(0);
      continue;
    }
    Stmt att(dst.db(), "ATTACH DATABASE ?1 AS src");
    att.bind(1, in);
    att.run();
    std::size_t n = 0;
    try {
      bool src_series = true;
      {
        Stmt s(dst.db(), "SELECT settings FROM src.study WHERE id = 1");
        if (s.step()) src_series = nlohmann::json::parse(s.text(0)).value("series", true);
      }
      dst.transaction([&] {
        dst.exec("CREATE TEMP TABLE wanted (run_id TEXT PRIMARY KEY)");
        Stmt w(dst.db(), "INSERT OR IGNORE INTO temp.wanted (run_id) VALUES (?1)");
        for (const auto& id : wanted) {
          w.bind(1, id);
          w.run();
        }
        // The same run id and the same resolved scene, output settings included (a run id leaves
        // out output.*), ended as a result or a named stop (class finished or not_fitted; a failed
        // run is computed again), with no fields file, and with a series when this study keeps one.
        dst.exec(fmt::format(
            "CREATE TEMP TABLE reused AS SELECT s.run_id FROM src.runs s JOIN main.runs m ON m.run_id = s.run_id "
            "WHERE s.run_id IN (SELECT run_id FROM temp.wanted) AND s.scene = m.scene AND ({}) IN ('finished', "
            "'not_fitted') AND s.fields_file IS NULL AND {}",
            status_class_sql("s.status"), st.series && !src_series ? "0" : "1"));
        {
          Stmt c(dst.db(), "SELECT count(*) FROM temp.reused");
          c.step();
          n = std::size_t(c.integer(0));
        }
        copy_runs(dst, "temp.reused", st.series);
        dst.exec("DROP TABLE temp.reused");
        dst.exec("DROP TABLE temp.wanted");
      });
    } catch (...) {
      dst.exec("DETACH DATABASE src");
      throw;
    }
    dst.exec("DETACH DATABASE src");
    counts.push_back(n);
  }
  return counts;
}

}  // namespace hca::sweep
