// The store-backed engine runs of a calibration (see engine_runs.hpp).
#include "calib/engine_runs.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <set>

#include "sweep/executor.hpp"

namespace hca::calib {

namespace fs = std::filesystem;

sweep::Study calibration_study(const Calibration& cal) {
  sweep::Study st = cal.study;
  sweep::Factor f;
  f.kind = "points";
  for (const auto& p : cal.params) f.keys.push_back(p.key);
  for (const auto& k : cal.conditions) f.keys.push_back(k);
  f.where = SourceLoc{cal.file, 0, 0};
  st.factors = {f};
  return st;
}

sweep::Level level_from_values(const sweep::Study& st, const nlohmann::json& values, const SourceLoc& where) {
  std::set<std::string> derived;
  for (const auto& d : st.derived) derived.insert(d.key);
  sweep::Level l;
  for (const auto& [k, v] : values.items()) {
    if (derived.count(k)) continue;
    const ParamSpec* spec = st.is_variable(k) ? nullptr : find_param_spec(k);
    if (!st.is_variable(k) && !spec)
      throw InputError(where, k, v.dump(), "the store holds points with a key this calibration does not know",
                       "give another --db, or delete the store to start afresh");
    ParamValue x = v.is_number_integer() && spec && spec->type == ParamType::integer ? ParamValue(v.get<std::int64_t>())
                   : v.is_number()                                                   ? ParamValue(v.get<double>())
                   : v.is_boolean()                                                  ? ParamValue(v.get<bool>())
                                                                                     : ParamValue(v.get<std::string>());
    l.push_back({k, x, where});
  }
  return l;
}

std::optional<sweep::Point> point_of_values(const sweep::Study& st, std::size_t index, const nlohmann::json& values) {
  sweep::Study one = st;
  one.factors[0].levels = {level_from_values(st, values, SourceLoc{st.file, 0, 0})};
  sweep::Design d = sweep::expand(one);
  if (d.points.size() != 1) return std::nullopt;
  d.points[0].index = index;
  return std::move(d.points[0]);
}

EngineRuns::EngineRuns(const Calibration& cal, const std::string& db, int jobs, bool quiet, sweep::Executor* farm)
    : cal_(cal), db_(db), jobs_(std::max(1, jobs)), quiet_(quiet), study_(calibration_study(cal)), farm_(farm) {
  design_.columns = study_.columns();
  if (fs::exists(db_)) {
    sweep::Store r(db_, sweep::Store::Mode::read);
    const auto old = r.study();
    if (old && old->name != cal_.name)
      throw InputError(SourceLoc{db_, 0, 0}, "calibrate.name", "\"" + cal_.name + "\"",
                       "the store holds the study '" + old->name + "', not this calibration",
                       "give another --db, or name the calibration '" + old->name + "'");
  }
  store_ = std::make_unique<sweep::Store>(db_, sweep::Store::Mode::write);
  load_stored();
  session_info_ = {{"command", "calibrate"},
                   {"calibration", cal_.file},
                   {"method", cal_.method},
                   {"budget", cal_.budget},
                   {"jobs", jobs_},
                   {"host", sweep::host_name()},
                   {"provenance", provenance()}};
  session_ = store_->begin_session(session_info_);
}

EngineRuns::~EngineRuns() {
  try {
    if (store_) store_->end_session(session_);
  } catch (...) {
  }
}

void EngineRuns::record_progress(std::size_t evaluations, double last_chi2, double best_chi2) {
  nlohmann::json info = session_info_;
  info["progress"] = {{"distinct_runs", counts_.distinct},
                      {"evaluations", evaluations},
                      {"last_chi2", last_chi2},
                      {"best_chi2", best_chi2}};
  store_->update_session(session_, info);
}

sweep::Level EngineRuns::level_of(const std::vector<double>& theta, const DataRow& row) const {
  sweep::Level l;
  for (std::size_t j = 0; j < cal_.params.size(); ++j)
    l.push_back({cal_.params[j].key, ParamValue(theta[j]), cal_.params[j].where});
  for (std::size_t k = 0; k < cal_.conditions.size(); ++k) {
    const std::string& key = cal_.conditions[k];
    const ParamSpec* spec = study_.is_variable(key) ? nullptr : find_param_spec(key);
    const double x = row.conditions[k];
    const bool integer = spec && spec->type == ParamType::integer;
    l.push_back({key, integer ? ParamValue(std::int64_t(std::llround(x))) : ParamValue(x),
                 SourceLoc{cal_.data_file, int(row.line), int(k + 1)}});
  }
  return l;
}

std::string EngineRuns::key_of(const sweep::Level& level) const {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& a : level) j[a.key] = sweep::to_json(a.value);
  return j.dump();
}

std::size_t EngineRuns::add_points(const std::vector<sweep::Level>& levels) {
  const std::size_t first = design_.points.size();
  if (levels.empty()) return first;
  sweep::Study part = study_;
  part.factors[0].levels = levels;
  sweep::Design d = sweep::expand(part);
  if (first == 0)
    for (const auto& w : d.warnings) std::cerr << "hca calibrate: warning: " << w << "\n";
  std::set<std::string> have;
  for (std::size_t p : design_.run_points) have.insert(design_.points[p].run_id);
  for (std::size_t k = 0; k < d.points.size(); ++k) {
    sweep::Point pt = std::move(d.points[k]);
    pt.index = first + k;
    point_of_[key_of(levels[k])] = pt.index;
    if (have.insert(pt.run_id).second) design_.run_points.push_back(pt.index);
    design_.points.push_back(std::move(pt));
  }
  nlohmann::json list = nlohmann::json::array();
  for (const auto& p : design_.points) list.push_back({p.run_id, p.values});
  design_.hash = sha256_hex(nlohmann::json{{"columns", design_.columns}, {"points", list}, {"model", kModelVersion}}.dump());
  store_->write_design(study_, design_);
  store_->rebuild_view();  // readers (runs, export, report, status) work from the first point on
  return first;
}

void EngineRuns::load_stored() {
  std::vector<sweep::Level> levels;
  std::vector<std::string> ids;
  {
    sweep::Stmt q(store_->db(), "SELECT idx, run_id, params FROM points ORDER BY idx");
    while (q.step()) {
      ids.push_back(q.text(1));
      levels.push_back(level_from_values(study_, nlohmann::json::parse(q.text(2)), SourceLoc{db_, 0, 0}));
    }
  }
  if (levels.empty()) return;
  add_points(levels);
  for (std::size_t k = 0; k < ids.size(); ++k)
    if (design_.points[k].run_id != ids[k])
      throw InputError(SourceLoc{db_, 0, 0}, "", "",
                       fmt::format("the store holds point {} with run id {}, but this calibration's base gives it "
                                   "run id {} (the base scene, a derived setting or the model version changed)",
                                   k, ids[k], design_.points[k].run_id),
                       "give another --db, or delete the store to start afresh");
  sweep::Stmt r(store_->db(), "SELECT run_id, status FROM runs");
  while (r.step()) {
    const std::string st = r.text(1);
    if (sweep::is_finished(st) || sweep::is_failed(st)) results_[r.text(0)].status = st;
  }
  sweep::Stmt o(store_->db(), "SELECT run_id, name, value FROM outcomes");
  while (o.step())
    if (auto it = results_.find(o.text(0)); it != results_.end() && !o.is_null(2))
      it->second.outcomes[o.text(1)] = o.real(2);
}

RowOutcome EngineRuns::outcome_of(const std::string& run_id) const {
  RowOutcome out;
  out.run_id = run_id;
  out.a_fluid_Pa = NAN;
  const auto it = results_.find(run_id);
  if (it == results_.end()) return out;
  const Stored& s = it->second;
  out.status = s.status;
  if (auto a = s.outcomes.find("a_fluid_Pa"); a != s.outcomes.end()) out.a_fluid_Pa = a->second;
  const auto v = s.outcomes.find(cal_.outcome);
  const bool status_ok = needs_ok_status(cal_.outcome) ? s.status == "ok" : sweep::is_finished(s.status);
  if (status_ok && v != s.outcomes.end() && std::isfinite(v->second)) {
    out.ok = true;
    out.value = v->second;
  }
  return out;
}

std::size_t EngineRuns::new_runs(const std::vector<std::vector<double>>& thetas) {
  std::size_t n = 0;
  std::set<std::string> keys;
  for (const auto& th : thetas)
    for (const auto& row : cal_.rows) {
      const std::string k = key_of(level_of(th, row));
      const auto it = point_of_.find(k);
      if (it == point_of_.end()) n += keys.insert(k).second ? 1 : 0;  // (an upper bound: equal physics shares a run)
      else if (!asked_.count(design_.points[it->second].run_id)) n += keys.insert(k).second ? 1 : 0;
    }
  return n;
}

void EngineRuns::run_missing(const std::vector<std::string>& run_ids) {
  if (run_ids.empty()) return;
  std::map<std::string, std::size_t> first;
  for (std::size_t p : design_.run_points) first[design_.points[p].run_id] = p;
  const fs::path dir = fs::path(db_).parent_path().empty() ? fs::path(".") : fs::path(db_).parent_path();
  // the MPI farm's workers cannot know this growing design: each task carries its point's values
  std::unique_ptr<sweep::Executor> local;
  if (!farm_) local = sweep::make_thread_pool(study_, design_, dir, std::min<int>(jobs_, int(run_ids.size())));
  sweep::Executor* pool = farm_ ? farm_ : local.get();
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t next = 0, in_flight = 0, failed = 0;
  while (next < run_ids.size() || in_flight > 0) {
    while (next < run_ids.size() && in_flight < pool->capacity()) {
      const std::string& id = run_ids[next++];
      store_->mark_running({id}, session_);
      const std::size_t p = first.at(id);
      pool->submit(sweep::Task{p, id, 1, farm_ ? design_.points[p].values : nlohmann::json()});
      ++in_flight;
    }
    sweep::TaskResult r = pool->wait();
    --in_flight;
    store_->record(r, session_, study_.series);
    Stored s;
    s.status = r.status;
    if (sweep::is_finished(r.status)) {
      for (const auto& [name, v] : r.outcomes.items()) {
        if (v.is_number()) s.outcomes[name] = v.get<double>();
        else if (v.is_boolean()) s.outcomes[name] = v.get<bool>() ? 1.0 : 0.0;
      }
    }
    failed += sweep::is_finished(r.status) ? 0 : 1;
    // new outcome names appear as columns of the view as soon as they are stored (as in a sweep)
    if (sweep::is_finished(r.status) && r.outcomes.size() != outcome_names_) {
      store_->rebuild_view();
      outcome_names_ = r.outcomes.size();
    }
    results_[r.task.run_id] = std::move(s);
    ++counts_.executed;
  }
  store_->rebuild_view();
  if (!quiet_)
    std::cerr << fmt::format("hca calibrate: ran {} engine runs ({} failed) in {:.1f} s with {}; {} distinct so far\n",
                             run_ids.size(), failed,
                             std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
                             pool->describe(), counts_.distinct);
}

std::vector<std::vector<RowOutcome>> EngineRuns::evaluate(const std::vector<std::vector<double>>& thetas) {
  std::vector<std::vector<std::size_t>> idx(thetas.size());
  std::vector<sweep::Level> fresh;
  std::map<std::string, std::size_t> fresh_at;  // key -> position in fresh
  std::vector<std::vector<std::string>> keys(thetas.size());
  for (std::size_t t = 0; t < thetas.size(); ++t)
    for (const auto& row : cal_.rows) {
      sweep::Level l = level_of(thetas[t], row);
      std::string k = key_of(l);
      if (!point_of_.count(k) && !fresh_at.count(k)) {
        fresh_at[k] = fresh.size();
        fresh.push_back(std::move(l));
      }
      keys[t].push_back(std::move(k));
    }
  add_points(fresh);
  std::vector<std::string> missing;
  std::set<std::string> queued;
  for (const auto& ks : keys)
    for (const auto& k : ks) {
      const std::string& id = design_.points[point_of_.at(k)].run_id;
      ++counts_.asked;
      if (!asked_.count(id)) {
        asked_[id] = true;
        ++counts_.distinct;
        if (results_.count(id)) ++counts_.from_store;
      }
      if (!results_.count(id) && queued.insert(id).second) missing.push_back(id);
    }
  run_missing(missing);
  std::vector<std::vector<RowOutcome>> out(thetas.size());
  std::size_t failed = 0;
  for (std::size_t t = 0; t < thetas.size(); ++t)
    for (const auto& k : keys[t]) out[t].push_back(outcome_of(design_.points[point_of_.at(k)].run_id));
  std::set<std::string> bad;
  for (const auto& [id, yes] : asked_)
    if (!outcome_of(id).ok) bad.insert(id);
  failed = bad.size();
  counts_.failed = failed;
  return out;
}

}  // namespace hca::calib
