// `hca runs`, `hca show`, `hca export --series`: a study's store read without SQL.
#include "sweep/inspect.hpp"

#include "engine/validity.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <regex>
#include <set>

#include "engine/params.hpp"
#include "engine/protocol.hpp"
#include "engine/run.hpp"
#include "engine/scene.hpp"
#include "engine/simulation.hpp"
#include "sweep/runner.hpp"
#include "sweep/store.hpp"

namespace hca::sweep {

namespace fs = std::filesystem;

namespace {

toml::table parse_toml(const std::string& file) {
  if (!fs::exists(file)) throw InputError(SourceLoc{file, 0, 0}, "", "", "study file not found", "a readable TOML file");
  try {
    return toml::parse_file(file);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw InputError(SourceLoc{file, int(b.line), int(b.column)}, "", "",
                     "TOML syntax error: " + std::string(e.description()), "valid TOML (see docs/sweep.md)");
  }
}

}  // namespace

bool is_calibration_file(const std::string& file) { return parse_toml(file).contains("calibrate"); }

std::string study_name_of(const std::string& file) {
  const toml::table root = parse_toml(file);
  if (auto name = root["study"]["name"].value<std::string>()) return *name;
  if (auto name = root["calibrate"]["name"].value<std::string>()) return *name;  // a calibration file
  return fs::path(file).stem().string();
}

std::string store_of(const std::string& source, const std::string& db) {
  if (!db.empty()) return db;
  if (source.empty())
    throw InputError(SourceLoc{}, "", "", "no study or store given", "a STUDY.toml, a store (.sqlite) or --db PATH");
  if (fs::path(source).extension() == ".toml") return default_db(study_name_of(source), std::nullopt);
  return source;
}

void open_output_file(std::ofstream& file, const std::string& out, const std::string& option) {
  const fs::path p(out);
  auto refuse = [&](const std::string& problem) {
    throw InputError(SourceLoc{option, 0, 0}, option, out, problem,
                     "a file path whose folder exists or can be created (or leave " + option +
                         " out for standard output)");
  };
  std::error_code ec;
  if (fs::is_directory(p, ec)) refuse("this is a folder, not a file");
  if (!p.parent_path().empty()) {
    fs::create_directories(p.parent_path(), ec);
    if (ec || !fs::is_directory(p.parent_path()))
      refuse(fmt::format("its folder {} cannot be created ({})", p.parent_path().string(),
                         ec ? ec.message() : "a file of that name is in the way"));
  }
  file.open(out);
  if (!file) refuse(fmt::format("cannot be written ({})", std::strerror(errno)));
}

namespace {

std::string cell_text(const Stmt& s, int c) {
  switch (s.type(c)) {
    case SQLITE_NULL: return "-";
    case SQLITE_INTEGER: return std::to_string(s.integer(c));
    case SQLITE_FLOAT: return fmt::format("{:.6g}", s.real(c));
    default: return s.text(c);
  }
}

std::string json_text(const nlohmann::json& v) {
  if (v.is_number_float()) return fmt::format("{:.6g}", v.get<double>());
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

// The stores a run id is looked up in, in order.
std::vector<std::string> candidate_stores(const std::string& source, const std::string& db) {
  if (!db.empty() || !source.empty()) return {store_of(source, db)};
  std::vector<std::string> studies, shards;
  std::error_code ec;
  if (fs::is_directory("results", ec))
    for (const auto& d : fs::directory_iterator("results", ec)) {
      if (!d.is_directory()) continue;
      for (const auto& f : fs::directory_iterator(d.path(), ec)) {
        const std::string name = f.path().filename().string();
        if (f.path().extension() != ".sqlite") continue;
        (name == "study.sqlite" ? studies : shards).push_back(f.path().string());
      }
    }
  std::sort(studies.begin(), studies.end());
  std::sort(shards.begin(), shards.end());
  studies.insert(studies.end(), shards.begin(), shards.end());
  return studies;
}

struct Found {
  std::string db, run_id;
};

bool looks_like_run_id(const std::string& s) {
  static const std::regex hex("[0-9a-f]{4,16}");
  return std::regex_match(s, hex);
}

// The store holding the run `id` (a run id or a unique prefix of one, 4 hex digits or more).
Found find_run(const std::string& id, const std::string& source, const std::string& db) {
  if (!looks_like_run_id(id))
    throw InputError(SourceLoc{}, "run", id, "not a run id",
                     "16 hex digits as `hca runs STUDY` lists them (or a unique prefix of 4 or more), or a "
                     "folder written by `hca run`");
  const auto stores = candidate_stores(source, db);
  if ((!db.empty() || !source.empty()) && !fs::exists(stores.front()))  // the store named: it must exist
    throw InputError(SourceLoc{stores.front(), 0, 0}, "", "", "no such results store: the file does not exist",
                     "the store of a study that has been swept (run `hca sweep STUDY.toml` first), or the right "
                     "store with --db PATH");
  std::string searched;
  for (const auto& path : stores) {
    searched += (searched.empty() ? "" : ", ") + path;
    if (!fs::exists(path)) continue;
    Store s(path, Store::Mode::read);
    Stmt q(s.db(), "SELECT run_id FROM runs WHERE substr(run_id, 1, ?2) = ?1");
    q.bind(1, id).bind(2, std::int64_t(id.size()));
    std::vector<std::string> hits;
    while (q.step()) hits.push_back(q.text(0));
    if (hits.size() > 1)
      throw InputError(SourceLoc{path, 0, 0}, "run", id,
                       fmt::format("the prefix matches {} runs ({}, {}, ...)", hits.size(), hits[0], hits[1]),
                       "more digits of the run id");
    if (hits.size() == 1) return {path, hits[0]};
  }
  if (stores.empty())
    throw InputError(SourceLoc{}, "run", id, "no store to look in: no results/*/*.sqlite under the current folder",
                     "--db PATH or a STUDY.toml to say where the run is stored");
  throw InputError(SourceLoc{}, "run", id, "no such run in " + searched,
                   "a run id from `hca runs STUDY`, and --db PATH or a STUDY.toml naming its store");
}

// The engine's scene again from a stored resolved scene (for the stage list).
std::optional<Scene> scene_from_resolved(const nlohmann::json& resolved, const std::string& expect_id) {
  try {
    ParamSet p;
    for (const auto& [k, v] : resolved.items()) {
      if (!find_param_spec(k)) continue;
      ParamValue pv;
      if (v.is_boolean()) pv = v.get<bool>();
      else if (v.is_number_integer()) pv = v.get<std::int64_t>();
      else if (v.is_number()) pv = v.get<double>();
      else if (v.is_string()) pv = v.get<std::string>();
      else continue;
      try {
        p.set(k, pv, SourceLoc{"<stored scene>", 0, 0});
      } catch (const InputError&) {
        // A resolved "unset" (e.g. run.max_time = 0: no limit) is not a value one can set; the
        // default it stands for comes back in resolve_scene, and the run id below confirms it.
      }
    }
    Scene sc = resolve_scene(p);
    if (!expect_id.empty() && run_id(sc) != expect_id) return std::nullopt;
    return sc;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::string stage_text(const nlohmann::json& stages) {
  if (stages.is_string()) return stages.get<std::string>();
  std::string s;
  if (stages.is_array())
    for (const auto& x : stages) s += (s.empty() ? "" : " -> ") + json_text(x);
  return s.empty() ? stages.dump() : s;
}

void print_scene(const nlohmann::json& scene) {
  std::cout << "scene (resolved):\n";
  for (const auto& [k, v] : scene.items()) std::cout << fmt::format("  {:<36} {}\n", k, v.dump());
}

void print_outcomes(const std::vector<std::pair<std::string, std::string>>& o, const std::string& title) {
  std::cout << title << ":\n";
  for (const auto& [k, v] : o) std::cout << fmt::format("  {:<36} {}\n", k, v);
}

int show_dir(const fs::path& dir) {
  const fs::path summary = dir / "summary.json";
  if (!fs::exists(summary))
    throw InputError(SourceLoc{dir.string(), 0, 0}, "", "", "no summary.json in this folder",
                     "a folder written by `hca run ... --out DIR`, or a run id");
  nlohmann::json j;
  try {
    std::ifstream in(summary);
    in >> j;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(SourceLoc{summary.string(), 0, 0}, "", "", std::string("not valid JSON: ") + e.what(),
                     "a summary.json written by `hca run`");
  }
  const auto out = j.value("outcomes", nlohmann::json::object());
  std::cout << fmt::format("run {} (folder {})\nstatus {}: {}\n", j.value("run_id", std::string("?")), dir.string(),
                           out.value("status", std::string("?")), out.value("stop_reason", std::string()));
  if (j.contains("derived") && j["derived"].contains("stages"))
    std::cout << "stages: " << stage_text(j["derived"]["stages"]) << "\n";
  std::vector<std::pair<std::string, std::string>> o;
  for (const auto& [k, v] : out.items())
    if (k != "status" && k != "stop_reason") o.emplace_back(k, json_text(v));
  print_outcomes(o, "outcomes");
  print_scene(j.value("scene", nlohmann::json::object()));
  std::cout << "files:\n";
  for (const char* f : {"summary.json", "series.csv", "profiles.csv"})
    std::cout << fmt::format("  {}{}\n", (dir / f).string(), fs::exists(dir / f) ? "" : " (missing)");
  return 0;
}

}  // namespace

int list_runs(const std::string& source, const std::string& db_opt) {
  const std::string db = store_of(source, db_opt);
  Store s(db, Store::Mode::read);
  const auto st = s.study();
  const std::vector<std::string> columns = st ? st->columns : std::vector<std::string>{};
  Stmt q(s.db(), "SELECT * FROM results ORDER BY point");
  std::map<std::string, int> col;
  for (int c = 0; c < q.columns(); ++c) col[q.name(c)] = c;
  std::vector<std::string> head = {"point", "run_id", "status"};
  for (const auto& c : columns) head.push_back(c);
  head.push_back("strength_MPa");
  std::vector<std::vector<std::string>> rows;
  std::map<std::string, int> by_status;
  std::set<std::string> flagged;
  while (q.step()) {
    std::vector<std::string> r;
    for (std::size_t k = 0; k + 1 < head.size(); ++k)
      r.push_back(col.count(head[k]) ? cell_text(q, col[head[k]]) : "-");
    const auto it = col.find("strength_Pa");
    std::string mark;  // "*": the strength is beyond the model's measured validity (engine/validity.hpp)
    if (it != col.end() && !q.is_null(it->second) && col.count("run_id")) {
      Stmt sc(s.db(), "SELECT scene FROM runs WHERE run_id = ?1");
      sc.bind(1, cell_text(q, col["run_id"]));
      if (sc.step())
        for (const ValidityFlag& f : validity_flags(nlohmann::json::parse(sc.text(0))))
          if (std::find(f.outcomes.begin(), f.outcomes.end(), "strength_Pa") != f.outcomes.end()) {
            mark = "*";
            flagged.insert(f.name + ": " + f.text);
          }
    }
    r.push_back(it == col.end() || q.is_null(it->second) ? "-" : fmt::format("{:.4f}{}", q.real(it->second) * 1e-6, mark));
    ++by_status[r[2]];
    rows.push_back(std::move(r));
  }
  std::string counts;
  for (const auto& [k, n] : by_status) counts += fmt::format("{}{} {}", counts.empty() ? "" : ", ", n, k);
  std::cout << fmt::format("# study {}: store {}; {}{}{}\n", st ? st->name : "?", db, count_of(rows.size(), "run"),
                           counts.empty() ? "" : ": ", counts);
  std::vector<std::size_t> width(head.size());
  for (std::size_t k = 0; k < head.size(); ++k) {
    width[k] = head[k].size();
    for (const auto& r : rows) width[k] = std::max(width[k], r[k].size());
  }
  auto line = [&](const std::vector<std::string>& r) {
    std::string l;
    for (std::size_t k = 0; k < r.size(); ++k)
      l += k + 1 < r.size() ? fmt::format("{:<{}}  ", r[k], width[k]) : r[k];
    std::cout << l << "\n";
  };
  line(head);
  for (const auto& r : rows) line(r);
  for (const auto& f : flagged)
    std::cout << fmt::format("# * strength beyond the model's measured validity ({}): hca fit and hca report leave it "
                             "out (docs/model.md, \"The validity envelope\")\n",
                             f);
  return 0;
}

// The run's stage list as the store recorded it (runs.derived); a run recorded before the store
// kept it (schema < 4) has it decided again from its stored scene, and says so.
void print_stages(const Store& s, const std::string& run_id, const nlohmann::json& scene) {
  if (s.has_column("runs", "derived")) {
    Stmt q(s.db(), "SELECT derived FROM runs WHERE run_id = ?1");
    q.bind(1, run_id);
    if (q.step() && !q.is_null(0)) {
      const auto d = nlohmann::json::parse(q.text(0));
      std::cout << "stages: " << stage_text(d.value("stages", nlohmann::json())) << "\n";
      return;
    }
  }
  if (const auto sc = scene_from_resolved(scene, run_id)) {
    const Simulation sim(*sc);
    std::cout << "stages: " << stage_text(sim.derived().value("stages", nlohmann::json()))
              << " (decided again from the stored scene: the store did not record them)\n";
  } else {
    std::cout << "stages: (not recorded, and cannot be decided again from the stored scene with this hca)\n";
  }
}

int show_run(const std::string& target, const std::string& source, const std::string& db) {
  if (fs::is_directory(target)) return show_dir(target);
  const Found f = find_run(target, source, db);
  Store s(f.db, Store::Mode::read);
  const auto st = s.study();
  Stmt r(s.db(), "SELECT scene, status, message, wall_s, attempts, worker, code_version, finished_at, fields_file, "
                 "failed_outcomes FROM runs WHERE run_id = ?1");
  r.bind(1, f.run_id);
  r.step();
  const nlohmann::json scene = nlohmann::json::parse(r.text(0));
  const std::string status = r.text(1);
  std::cout << fmt::format("run {} (study {}, store {})\nstatus {}{}{}\n", f.run_id, st ? st->name : "?", f.db,
                           status, r.text(2).empty() ? "" : ": ", r.text(2));
  if (!r.is_null(3))
    std::cout << fmt::format("wall time {:.3g} s, attempts {}, worker {}, code {}, finished {}\n", r.real(3),
                             r.integer(4), r.text(5), r.text(6), r.text(7));
  {
    Stmt p(s.db(), "SELECT idx, params FROM points WHERE run_id = ?1 ORDER BY idx");
    p.bind(1, f.run_id);
    std::string pts;
    int n = 0;
    while (p.step()) {
      if (n++ < 8) {
        std::string vals;
        const auto params = nlohmann::json::parse(p.text(1));
        for (const auto& [k, v] : params.items())
          vals += (vals.empty() ? "" : ", ") + k + " = " + json_text(v);
        pts += fmt::format("  point {}: {}\n", p.integer(0), vals);
      }
    }
    if (n > 8) pts += fmt::format("  ... ({} points in all)\n", n);
    std::cout << "points:\n" << pts;
  }
  print_stages(s, f.run_id, scene);
  std::vector<std::pair<std::string, std::string>> o;
  {
    Stmt q(s.db(), "SELECT name, value FROM outcomes WHERE run_id = ?1 ORDER BY name");
    q.bind(1, f.run_id);
    while (q.step()) o.emplace_back(q.text(0), q.is_null(1) ? "null" : fmt::format("{:.6g}", q.real(1)));
  }
  if (!r.is_null(9))
  {
    const auto failed = nlohmann::json::parse(r.text(9));
    for (const auto& [k, v] : failed.items()) o.emplace_back(k, json_text(v));
  }
  if (o.empty()) std::cout << "outcomes: none (status " << status << ")\n";
  else print_outcomes(o, is_finished(status) ? "outcomes" : "outcomes (of the failed run; not in `results`)");
  if (scene.is_object() && scene.contains("scene.kind")) {
    const auto flags = validity_flags(scene);
    std::cout << "validity: " << (flags.empty() ? "inside the model's measured validity" : "") << "\n";
    for (const auto& fl : flags)
      std::cout << fmt::format("  outside: {} ({}): {}; hca fit and hca report leave them out\n", fl.name, fl.text,
                               fmt::join(fl.outcomes, ", "));
  }
  print_scene(scene);
  std::int64_t series_rows = 0;
  {
    Stmt q(s.db(), "SELECT COUNT(DISTINCT idx) FROM series WHERE run_id = ?1");
    q.bind(1, f.run_id);
    if (q.step()) series_rows = q.integer(0);
  }
  const fs::path dir = fs::path(f.db).parent_path();
  std::cout << "files:\n" << fmt::format("  store {}\n", f.db);
  std::cout << (series_rows > 0 ? fmt::format("  series: {} rows in the store (`hca export --series {} --db {}`)\n",
                                              series_rows, f.run_id, f.db)
                                : std::string("  series: none stored\n"));
  if (!r.is_null(8)) {
    const fs::path h5 = dir / r.text(8);
    fs::path xmf = h5;
    xmf.replace_extension(".xmf");
    for (const auto& p : {h5, xmf})
      std::cout << fmt::format("  fields {}{}\n", p.string(), fs::exists(p) ? "" : " (missing)");
  } else {
    std::cout << "  fields: none\n";
  }
  return 0;
}

int export_series(const std::string& run, const std::string& source, const std::string& db,
                  const std::string& out) {
  const Found f = find_run(run, source, db);
  Store s(f.db, Store::Mode::read);
  std::string status, kind;
  {
    Stmt q(s.db(), "SELECT status, scene FROM runs WHERE run_id = ?1");
    q.bind(1, f.run_id);
    q.step();
    status = q.text(0);
    kind = nlohmann::json::parse(q.text(1)).value("scene.kind", protocol_table().front().kind);
  }
  bool study_stores_series = true;
  {
    Stmt q(s.db(), "SELECT settings FROM study WHERE id = 1");
    if (q.step()) study_stores_series = nlohmann::json::parse(q.text(0)).value("series", true);
  }
  std::vector<std::string> names;
  std::map<std::int64_t, std::map<std::string, std::string>> rows;
  {
    Stmt q(s.db(), "SELECT name, idx, value FROM series WHERE run_id = ?1");
    q.bind(1, f.run_id);
    std::set<std::string> seen;
    while (q.step()) {
      if (seen.insert(q.text(0)).second) names.push_back(q.text(0));
      rows[q.integer(1)][q.text(0)] = q.is_null(2) ? "" : fmt::format("{:.17g}", q.real(2));
    }
  }
  if (rows.empty()) {
    const std::string why =
        !study_stores_series ? "the study stored no series (its [study] table has series = false)"
        : !is_finished(status) ? "the run has status " + status + " (only finished runs store a series)"
                               : "no series is stored for it";
    throw InputError(SourceLoc{f.db, 0, 0}, "run", f.run_id, why,
                     "`hca show " + f.run_id + "` gives its scene; `hca run` of that scene writes series.csv");
  }
  // The engine's leading columns first (time, then the kind's reading), the others by name.
  const ProtocolSpec& spec = protocol_spec(kind);
  const std::vector<std::string> lead = {"time_s", spec.strain_column, spec.stress_column};
  std::sort(names.begin(), names.end(), [&](const std::string& a, const std::string& b) {
    const auto ia = std::find(lead.begin(), lead.end(), a) - lead.begin();
    const auto ib = std::find(lead.begin(), lead.end(), b) - lead.begin();
    return ia != ib ? ia < ib : a < b;
  });
  std::ofstream file;
  std::ostream* os = &std::cout;
  if (!out.empty() && out != "-") {
    open_output_file(file, out, "--out");
    os = &file;
  }
  for (std::size_t k = 0; k < names.size(); ++k) *os << (k ? "," : "") << names[k];
  *os << "\n";
  for (const auto& [idx, row] : rows) {
    for (std::size_t k = 0; k < names.size(); ++k) {
      const auto it = row.find(names[k]);
      *os << (k ? "," : "") << (it == row.end() ? "" : it->second);
    }
    *os << "\n";
  }
  if (os == &file) std::cerr << fmt::format("hca export: wrote {} ({} rows of run {})\n", out, rows.size(), f.run_id);
  return 0;
}

}  // namespace hca::sweep
