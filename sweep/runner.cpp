// The sweep driver: expand, check the stored design, select the runs to do, farm them out and
// record each result (this process's main thread is the only writer).
#include "sweep/runner.hpp"

#include <fmt/format.h>

#include <cctype>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <thread>

#include "sweep/design.hpp"
#include "sweep/executor.hpp"
#include "sweep/inspect.hpp"
#include "sweep/interrupt.hpp"
#include "sweep/mpi_farm.hpp"
#include "sweep/progress.hpp"
#include "sweep/store.hpp"

namespace hca::sweep {

namespace fs = std::filesystem;

Shard parse_shard(const std::string& text, const std::string& origin) {
  Shard s;
  char slash = 0;
  std::size_t used = 0;
  try {
    const auto p = text.find('/');
    if (p == std::string::npos) throw std::invalid_argument("no slash");
    s.index = std::stoi(text.substr(0, p), &used);
    if (used != p) throw std::invalid_argument("index");
    const std::string n = text.substr(p + 1);
    s.count = std::stoi(n, &used);
    if (used != n.size()) throw std::invalid_argument("count");
    slash = '/';
  } catch (const std::exception&) {
  }
  if (slash != '/' || s.count < 1 || s.index < 0 || s.index >= s.count)
    throw InputError(SourceLoc{origin, 0, 0}, "--shard", text, "not a shard i/n with 0 <= i < n",
                     "e.g. --shard 0/4 ... --shard 3/4");
  return s;
}

std::optional<Shard> shard_from_env() {
  const char* id = std::getenv("SLURM_ARRAY_TASK_ID");
  const char* count = std::getenv("SLURM_ARRAY_TASK_COUNT");
  if (!id || !count) return std::nullopt;
  const char* min = std::getenv("SLURM_ARRAY_TASK_MIN");
  const long i = std::atol(id) - (min ? std::atol(min) : 0);
  return parse_shard(fmt::format("{}/{}", i, count), "SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT");
}

int shard_of(const std::string& run_id, const Shard& shard) {
  // The run id is 16 hex digits of a sha256: its value is uniform, so shards are even.
  std::uint64_t h = 0;
  for (char c : run_id.substr(0, 16)) h = h * 16 + std::uint64_t(std::isdigit(static_cast<unsigned char>(c)) ? c - '0' : (c | 0x20) - 'a' + 10);
  return int(h % std::uint64_t(shard.count));
}

std::string count_of(std::size_t n, const std::string& one, const std::string& many) {
  return fmt::format("{} {}", n, n == 1 ? one : many.empty() ? one + "s" : many);
}

std::string default_db(const std::string& name, const std::optional<Shard>& shard) {
  if (shard && shard->count > 1)
    return fmt::format("results/{}/shard-{}-of-{}.sqlite", name, shard->index, shard->count);
  return fmt::format("results/{}/study.sqlite", name);
}

namespace {

std::string values_text(const nlohmann::json& v) {
  std::string s;
  for (const auto& [k, x] : v.items()) s += (s.empty() ? "" : " ") + k + "=" + x.dump();
  return s;
}

std::size_t stored_point_count(Store& s) {
  Stmt q(s.db(), "SELECT COUNT(*) FROM points");
  q.step();
  return std::size_t(q.integer(0));
}

std::set<std::string> stored_run_ids(Store& s) {
  std::set<std::string> ids;
  Stmt q(s.db(), "SELECT DISTINCT run_id FROM points");
  while (q.step()) ids.insert(q.text(0));
  return ids;
}

// How a changed design relates to the stored one: runs kept (in both), new, and dropped (stored
// runs no point of the new design refers to).
struct DesignChange {
  std::size_t kept = 0, added = 0, dropped = 0;
};
DesignChange compare_designs(Store& s, const Design& d) {
  const auto old_ids = stored_run_ids(s);
  std::set<std::string> new_ids;
  for (const auto& p : d.points) new_ids.insert(p.run_id);
  DesignChange c;
  for (const auto& id : new_ids) (old_ids.count(id) ? c.kept : c.added) += 1;
  for (const auto& id : old_ids) c.dropped += new_ids.count(id) ? 0 : 1;
  return c;
}

// A study that grew (every stored run is still in the design) continues: the stored runs are kept
// and only the new ones run. A design that drops stored runs is refused unless --force (which
// fixes the new design, deletes the dropped runs and reruns every point).
void check_design(const std::string& db, const Study& st, const Design& d, bool force, Progress* log) {
  if (!fs::exists(db)) return;
  Store r(db, Store::Mode::read);
  const auto old = r.study();
  if (!old) return;
  if (old->design_hash != d.hash) {
    const DesignChange c = compare_designs(r, d);
    if (c.dropped == 0) {
      if (log) log->note(fmt::format("hca sweep: the study grew since {} was started: {}; {} kept", db,
                                     count_of(c.added, "new run"), count_of(c.kept, "stored run")));
      return;
    }
    if (force) {
      if (log) log->note(fmt::format("hca sweep: the study changed since {} was started; --force: replacing "
                                     "its design and rerunning every point", db));
      return;
    }
    throw InputError(SourceLoc{st.file, 0, 0}, "", "",
                     fmt::format("the study changed since its sweep started: {} now expands to {} points "
                                 "(design {}), {} holds {} points (design {}); {} not in the "
                                 "new design ({} kept, {} new)",
                                 st.file, d.points.size(), d.hash.substr(0, 12), db, stored_point_count(r),
                                 old->design_hash.substr(0, 12),
                                 c.dropped == 1 ? "1 stored run is" : count_of(c.dropped, "stored run") + " are", c.kept,
                                 c.added),
                     "restore the study file (adding points or levels is fine: a study may grow), rerun "
                     "with --force to replace the stored design (every point reruns), or give another --db");
  }
  if (old->text_hash != sha256_hex(st.text) && log)
    log->note("hca sweep: the study file's text changed but its design did not; continuing");
}

}  // namespace

int run_sweep(const SweepOptions& o) {
  MpiSession mpi_session;
  const MpiContext& mpi = mpi_session.context();
  std::unique_ptr<Executor> farm;
  if (mpi.active && mpi.rank == 0 && !o.dry_run) farm = make_mpi_farm(mpi);  // stops workers on any exit

  std::optional<Shard> shard = o.shard ? o.shard : shard_from_env();
  auto db_of = [&](const Study& s) { return o.db.empty() ? default_db(s.name, shard) : o.db; };
  auto dir_of = [](const std::string& db) {
    return fs::path(db).parent_path().empty() ? fs::path(".") : fs::path(db).parent_path();
  };
  if (mpi.active && mpi.rank > 0) {
    // A worker expands the study itself; if that fails it still serves rank 0 (which fails the
    // same way and stops it), answering any task with an error.
    if (o.dry_run) return 0;
    std::optional<Study> wst;
    std::optional<Design> wd;
    try {
      wst = read_study(o.study_file);
      wd = expand(*wst);
    } catch (const std::exception&) {
      wst.reset();
      wd.reset();
    }
    mpi_worker(mpi, wst ? &*wst : nullptr, wd ? &*wd : nullptr, wst ? dir_of(db_of(*wst)) : fs::path("."));
    return wd ? 0 : 2;
  }
  const Study st = read_study(o.study_file);
  const Design d = expand(st);
  for (const auto& w : d.warnings) std::cerr << "hca sweep: warning: " << w << "\n";
  for (const auto& n : base_keys_swept(st)) std::cerr << "hca sweep: note: " << n << "\n";
  const std::string db = db_of(st);
  const fs::path results_dir = dir_of(db);
  for (const auto& in : o.reuse)
    if (fs::exists(db) && fs::exists(in) && fs::equivalent(in, db))
      throw InputError(SourceLoc{in, 0, 0}, "--reuse", in, "the store to reuse from is this sweep's own store",
                       "another study's store");

  // The distinct runs this invocation is responsible for, in design order. A run's shard is decided
  // by its run id (a hash), not its position, so a study that grows keeps every run in its shard.
  std::vector<std::size_t> mine;
  for (std::size_t k = 0; k < d.run_points.size(); ++k)
    if (!shard || shard_of(d.points[d.run_points[k]].run_id, *shard) == shard->index) mine.push_back(d.run_points[k]);

  if (o.dry_run) {
    std::map<std::string, std::string> statuses;
    std::string note = "new database";
    if (fs::exists(db)) {
      try {
        Store r(db, Store::Mode::read);
        statuses = r.run_statuses();
        const auto old = r.study();
        if (old && old->design_hash != d.hash) {
          const DesignChange c = compare_designs(r, d);
          note = c.dropped == 0
                     ? fmt::format("the study grew: {}, {} kept", count_of(c.added, "new run"), count_of(c.kept, "stored run"))
                     : fmt::format("the stored design DIFFERS: {} not in it (sweep would refuse "
                                   "without --force)", c.dropped == 1 ? "1 stored run is" : count_of(c.dropped, "stored run") + " are");
        } else {
          note = "stored design unchanged";
        }
      } catch (const std::exception& e) {
        note = std::string("unreadable: ") + e.what();
      }
    }
    std::set<std::string> in_shard;
    for (std::size_t p : mine) in_shard.insert(d.points[p].run_id);
    std::size_t would = 0, fresh = 0;
    std::set<std::string> counted;
    for (std::size_t p : d.run_points) fresh += statuses.count(d.points[p].run_id) ? 0 : 1;
    std::cout << fmt::format("# study {} ({}): {}, {}; database {} ({})\n", st.name,
                             st.file, count_of(d.points.size(), "point"), count_of(d.run_points.size(), "distinct run"), db, note);
    std::cout << "# point run_id status parameters\n";
    for (const auto& p : d.points) {
      std::string s = statuses.count(p.run_id) ? statuses[p.run_id] : "new";
      const bool todo = in_shard.count(p.run_id) &&
                        (o.force || !(is_finished(s) || (is_failed(s) && !o.rerun_failed)));
      if (!in_shard.count(p.run_id)) s += " (other shard)";
      else if (todo && counted.insert(p.run_id).second) ++would;
      std::cout << fmt::format("{} {} {} {}\n", p.index, p.run_id, s, values_text(p.values));
    }
    std::cout << fmt::format("# would run {} of {}{}; {} not in the store yet\n", would,
                             count_of(d.run_points.size(), "distinct run"),
                             shard ? fmt::format(" (shard {}/{})", shard->index, shard->count) : "", fresh);
    return 0;
  }

  Progress progress(0, o.quiet);
  check_design(db, st, d, o.force, &progress);
  Store store(db, Store::Mode::write);
  std::optional<InterruptMessage> interrupt;
  if (!mpi.active) {
    std::string cmd = "hca sweep " + shell_word(o.study_file) + " --db " + shell_word(db);
    if (o.shard) cmd += fmt::format(" --shard {}/{}", shard->index, shard->count);
    if (o.rerun_failed) cmd += " --rerun-failed";
    interrupt.emplace("hca sweep", db, cmd);
  }
  store.write_design(st, d);
  auto statuses = store.run_statuses();
  std::deque<Task> todo;
  std::size_t skipped = 0;
  for (std::size_t p : mine) {
    const std::string& s = statuses[d.points[p].run_id];
    const bool redo = o.force || (!is_finished(s) && !(is_failed(s) && !o.rerun_failed));
    if (redo) todo.push_back(Task{p, d.points[p].run_id, 1, {}});
    else ++skipped;
  }
  if (!o.reuse.empty() && !todo.empty()) {
    std::vector<std::string> wanted;
    for (const auto& t : todo) wanted.push_back(t.run_id);
    const auto counts = reuse_runs(store, st, o.reuse, wanted);
    for (std::size_t k = 0; k < counts.size(); ++k)
      if (!o.quiet)
        std::cerr << fmt::format("hca sweep: reused {} from {}{}\n", count_of(counts[k], "run"), o.reuse[k],
                                 st.fields ? " (none: this study writes fields, so its runs are computed here)" : "");
    statuses = store.run_statuses();
    std::erase_if(todo, [&](const Task& t) {
      const bool got = is_finished(statuses[t.run_id]);
      skipped += got ? 1 : 0;
      return got;
    });
  }
  std::unique_ptr<Executor> pool;
  Executor* ex = farm.get();
  if (!ex) {
    pool = make_thread_pool(st, d, results_dir, std::max(1, std::min<int>(o.jobs, int(std::max<std::size_t>(1, todo.size())))));
    ex = pool.get();
  }
  const nlohmann::json info = {{"command", "sweep"},
                               {"study", st.file},
                               {"executor", ex->describe()},
                               {"jobs", ex->capacity()},
                               {"host", host_name()},
                               {"shard", shard ? fmt::format("{}/{}", shard->index, shard->count) : ""},
                               {"force", o.force},
                               {"rerun_failed", o.rerun_failed},
                               {"reuse", o.reuse},
                               {"provenance", provenance()}};
  const int session = store.begin_session(info);
  store.rebuild_view();
  progress = Progress(todo.size(), o.quiet);
  if (!o.quiet)
    progress.note(fmt::format("hca sweep: study {}: {}, {}{}; {} to run, {} already done; "
                              "{}; database {}",
                              st.name, count_of(d.points.size(), "point"), count_of(d.run_points.size(), "distinct run"),
                              shard ? fmt::format(" (shard {}/{}: {})", shard->index, shard->count, mine.size()) : "",
                              todo.size(), skipped, ex->describe(), db));
  std::size_t in_flight = 0, outcome_names = 0;
  bool aborting = false;
  std::string abort_reason;
  while (in_flight > 0 || (!todo.empty() && !aborting)) {
    while (!aborting && !todo.empty() && in_flight < ex->capacity()) {
      const Task t = todo.front();
      todo.pop_front();
      store.mark_running({t.run_id}, session);
      ex->submit(t);
      ++in_flight;
    }
    TaskResult r = ex->wait();
    --in_flight;
    if (!is_finished(r.status) && st.policy == "retry" && r.task.attempt <= st.retries && !aborting) {
      progress.note(fmt::format("hca sweep: point {} run {} {} ({}); retry {} of {}", r.task.point,
                                r.task.run_id, r.status, r.message, r.task.attempt, st.retries));
      Task again = r.task;
      again.attempt += 1;
      todo.push_front(again);
      continue;
    }
    store.record(r, session, st.series);
    progress.finished(r, r.task.point);
    if (!is_finished(r.status) && st.policy == "abort" && !aborting) {
      aborting = true;
      abort_reason = fmt::format("point {} run {} {}: {}", r.task.point, r.task.run_id, r.status, r.message);
    }
    if (is_finished(r.status)) {
      // New outcome names appear as columns of the view as soon as they are stored.
      const std::size_t n = r.outcomes.size();
      if (n != outcome_names) {
        store.rebuild_view();
        outcome_names = n;
      }
    }
  }
  progress.done();
  store.rebuild_view();
  store.end_session(session);
  std::size_t finished = 0, failed = 0, other = 0;
  std::set<std::string> mine_ids;
  for (std::size_t p : mine) mine_ids.insert(d.points[p].run_id);
  for (const auto& [id, s] : store.run_statuses()) {
    if (!mine_ids.count(id)) continue;
    if (is_finished(s)) ++finished;
    else if (is_failed(s)) ++failed;
    else ++other;
  }
  std::cerr << fmt::format("hca sweep: {}: {} finished, {} failed, {} not run; results in {} (view `results`)\n",
                           st.name, finished, failed, other, db);
  if (aborting) {
    std::cerr << "hca sweep: policy abort: stopped after " << abort_reason << "\n";
    return 1;
  }
  return 0;
}

namespace {

// Status from the store alone: the study's base scene (or a CSV) is not on disk, so the study
// cannot be expanded; the stored design and runs still tell the progress.
int show_stored_status(const std::string& study_file, const std::string& db, const std::string& why) {
  Store s(db, Store::Mode::read);
  const auto old = s.study();
  const std::size_t points = stored_point_count(s);
  std::map<std::string, std::size_t> count;
  for (const auto& [id, status] : s.run_statuses()) ++count[status];
  std::size_t runs = 0;
  for (const auto& [k, n] : count) runs += n;
  std::cout << fmt::format("study {} ({}): {}, {} (as stored)\n",
                           old ? old->name : "?", study_file, count_of(points, "point"), count_of(runs, "distinct run"));
  std::cout << fmt::format("database {}: design as stored; the study file cannot be expanded now ({}), so a "
                           "change of the design cannot be checked\n",
                           db, why);
  for (const auto& [k, n] : count) std::cout << fmt::format("  {:<16} {}\n", k, n);
  return 0;
}

// A calibration file's status (its store is a study store, calib/): the runs by status and the
// latest calibrate session's progress, which `hca calibrate` records after each batch.
int show_calibration_status(const std::string& file, const std::string& db) {
  const std::string name = study_name_of(file);
  std::cout << fmt::format("calibration {} ({})\n", name, file);
  if (!fs::exists(db))
    throw InputError(SourceLoc{db, 0, 0}, "", "", "no such results store: the calibration has not started",
                     fmt::format("run `hca calibrate {}` first, or give the right store with --db PATH", file));
  Store s(db, Store::Mode::read);
  std::map<std::string, std::size_t> count;
  for (const auto& [id, status] : s.run_statuses()) ++count[status];
  std::cout << fmt::format("database {}:\n", db);
  for (const auto& [k, n] : count) std::cout << fmt::format("  {:<16} {}\n", k, n);
  Stmt q(s.db(), "SELECT started_at, finished_at, info FROM sessions ORDER BY id DESC");
  while (q.step()) {
    const nlohmann::json info = nlohmann::json::parse(q.text(2), nullptr, false);
    if (!info.is_object() || info.value("command", "") != "calibrate") continue;
    const std::string finished = q.text(1);
    std::cout << fmt::format("last calibration session: started {}, {}; method {}, budget {} distinct runs\n",
                             q.text(0), finished.empty() ? "not finished (running, or interrupted)" : "finished " + finished,
                             info.value("method", "?"), info.contains("budget") ? info["budget"].dump() : "?");
    if (info.contains("progress")) {
      const auto& p = info["progress"];
      std::cout << fmt::format("  {} asked, {}; last chi2 {:.6g}, best chi2 {:.6g}\n",
                               count_of(p.value("distinct_runs", std::size_t(0)), "distinct run"),
                               count_of(p.value("evaluations", std::size_t(0)), "evaluation"),
                               p.value("last_chi2", NAN), p.value("best_chi2", NAN));
    } else {
      std::cout << "  no evaluation finished in that session yet\n";
    }
    return 0;
  }
  std::cout << "no calibration session in this store\n";
  return 0;
}

}  // namespace

int show_status(const std::string& study_file, const std::string& db_opt) {
  const std::optional<Shard> shard = shard_from_env();
  if (is_calibration_file(study_file))
    return show_calibration_status(study_file, db_opt.empty() ? default_db(study_name_of(study_file), std::nullopt) : db_opt);
  std::optional<Study> parsed;
  std::optional<Design> design;
  std::string why;
  try {
    parsed = read_study(study_file);
    design = expand(*parsed);
  } catch (const InputError& e) {
    // Without the base scene (or a point file) the study cannot be expanded: its store, if any,
    // still answers. A study file that is itself broken is an error as before.
    const std::string db = db_opt.empty() ? default_db(study_name_of(study_file), shard) : db_opt;
    const bool file_missing = e.problem.find("not found") != std::string::npos && e.where.file != "";
    if (!fs::exists(db) || !file_missing || !fs::exists(study_file)) throw;
    why = e.what();
  }
  if (!design) return show_stored_status(study_file, db_opt.empty() ? default_db(study_name_of(study_file), shard) : db_opt, why);
  const Study& st = *parsed;
  const Design& d = *design;
  const std::string db = db_opt.empty() ? default_db(st.name, shard) : db_opt;
  std::cout << fmt::format("study {} ({}): {}, {}\n", st.name, study_file,
                           count_of(d.points.size(), "point"), count_of(d.run_points.size(), "distinct run"));
  if (!fs::exists(db))  // not started: no store to report on (exit 2, README "Exit codes")
    throw InputError(SourceLoc{db, 0, 0}, "", "", "no such results store: the study has not been swept yet",
                     fmt::format("run `hca sweep {}` first, or give the right store with --db PATH", study_file));
  Store s(db, Store::Mode::read);
  const auto old = s.study();
  const auto statuses = s.run_statuses();
  std::map<std::string, std::size_t> count;
  for (std::size_t p : d.run_points) {
    auto it = statuses.find(d.points[p].run_id);
    ++count[it == statuses.end() ? "not in database" : it->second];
  }
  std::cout << fmt::format("database {}: design {}\n", db,
                           !old ? "not fixed yet"
                           : old->design_hash == d.hash ? "unchanged"
                                                        : "CHANGED since the sweep started (see `hca sweep --dry-run`)");
  for (const auto& [k, n] : count) std::cout << fmt::format("  {:<16} {}\n", k, n);
  Stmt f(s.db(), "SELECT r.run_id, r.status, r.message FROM runs r WHERE r.status IN " + statuses_sql(StatusClass::failed));
  int shown = 0;
  while (f.step() && shown++ < 10) std::cout << fmt::format("  failed {} {}: {}\n", f.text(0), f.text(1), f.text(2));
  return 0;
}

int export_results(const std::string& arg, const std::string& out) {
  const std::string db = store_of(arg, "");
  Store s(db, Store::Mode::read);
  if (out.empty() || out == "-") {
    export_csv(s, std::cout);
    return 0;
  }
  std::ofstream f;
  open_output_file(f, out, "--out");
  export_csv(s, f);
  std::cerr << "hca export: wrote " << out << "\n";
  return 0;
}

}  // namespace hca::sweep
