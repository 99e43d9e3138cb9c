// `hca fit STUDY` / `hca plot STUDY`: the results view of a study's store as a fit Table, and the
// record of each fit (JSON beside the store, a row of its `fits` table).
#include "app/study_table.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <stdexcept>

#include <fmt/format.h>

#include "engine/run.hpp"
#include "sweep/design.hpp"
#include "sweep/fits.hpp"
#include "sweep/inspect.hpp"
#include "sweep/runner.hpp"
#include "sweep/store.hpp"
#include "sweep/study.hpp"

namespace fs = std::filesystem;

namespace hca::cli {

namespace {

bool is_study_file(const std::string& s) { return fs::path(s).extension() == ".toml"; }

// Runs by status in the results view (one row per distinct run).
std::map<std::string, std::int64_t> status_counts(sweep::Store& store) {
  std::map<std::string, std::int64_t> m;
  sweep::Stmt s(store.db(), "SELECT status, COUNT(*) FROM results GROUP BY status");
  while (s.step()) m[s.text(0)] = s.integer(1);
  return m;
}

// The fit JSON's parameters/quality/columns; for a collapse those of the best candidate.
const nlohmann::json& main_fit(const nlohmann::json& fit) {
  const std::string law = fit.value("law", "");
  if ((law == "collapse" || law == "c_solid") && fit.contains("candidates") && !fit["candidates"].empty() &&
      fit["candidates"][0].contains("fit"))
    return fit["candidates"][0]["fit"];
  return fit;
}

}  // namespace

std::string study_db(const std::string& study) {
  if (!is_study_file(study)) return study;
  // The name alone (not the base scene): a study's store is found even when its base is gone.
  return sweep::default_db(sweep::study_name_of(study), std::nullopt);
}

fit::Table load_study_table(const std::string& study) {
  const std::string db = study_db(study);
  if (!fs::exists(db))
    throw std::runtime_error(fmt::format("{}: no results store {} (run `hca sweep {}` first)", study, db, study));
  sweep::Store store(db, sweep::Store::Mode::read);
  if (is_study_file(study)) {
    // The store may hold an older design of the study: say so (the fit then uses what is stored).
    // Without its base scene the study cannot be expanded; the store alone is used.
    try {
      const sweep::Study st = sweep::read_study(study);
      const auto stored = store.study();
      if (stored && stored->design_hash != sweep::expand(st).hash)
        std::cerr << fmt::format("hca: note: {} holds another design of study '{}' than {} (run `hca sweep` to "
                                 "update it); using the stored runs\n",
                                 db, st.name, study);
    } catch (const InputError& e) {
      std::cerr << fmt::format("hca: note: {} cannot be expanded now ({}); using the runs stored in {}\n", study,
                               e.what(), db);
    }
  }
  fit::Table t;
  t.source = db + " (results view)";
  sweep::Stmt s(store.db(), "SELECT * FROM results ORDER BY point");
  const int n = s.columns();
  int status_col = -1;
  int run_col = -1;
  std::vector<int> keep;
  for (int c = 0; c < n; ++c) {
    const std::string name = s.name(c);
    if (name == "status") status_col = c;
    if (name == "run_id") run_col = c;
    if (name == "run_id" || name == "status" || name == "message") continue;
    keep.push_back(c);
    t.columns.push_back(name);
  }
  std::map<std::string, std::vector<std::int64_t>> left_out;  // status -> points
  std::vector<std::string> row_runs;                          // run id of each kept row
  while (s.step()) {
    const std::string status = status_col >= 0 ? s.text(status_col) : "ok";
    if (status != "ok") {
      left_out[status].push_back(s.integer(0));
      continue;
    }
    std::vector<double> row;
    row.reserve(keep.size());
    for (int c : keep) {
      const int ty = s.type(c);
      row.push_back(ty == SQLITE_INTEGER || ty == SQLITE_FLOAT ? s.real(c) : std::numeric_limits<double>::quiet_NaN());
    }
    t.rows.push_back(std::move(row));
    row_runs.push_back(run_col >= 0 ? s.text(run_col) : std::string());
  }
  // Every numeric key of each run's stored resolved scene that is not swept becomes a column too
  // (e.g. the material constants that `fit --law collapse` needs): the store alone is enough.
  {
    std::map<std::string, std::map<std::size_t, double>> extra;  // key -> row -> value
    sweep::Stmt q(store.db(), "SELECT scene FROM runs WHERE run_id = ?1");
    for (std::size_t i = 0; i < row_runs.size(); ++i) {
      q.bind(1, row_runs[i]);
      if (q.step()) {
        const auto scene = nlohmann::json::parse(q.text(0), nullptr, false);
        if (scene.is_object())
          for (const auto& [k, v] : scene.items())
            if (v.is_number() && std::find(t.columns.begin(), t.columns.end(), k) == t.columns.end())
              extra[k][i] = v.get<double>();
      }
      q.reset();
    }
    for (const auto& [k, vals] : extra) {
      t.columns.push_back(k);
      for (std::size_t i = 0; i < t.rows.size(); ++i) {
        const auto it = vals.find(i);
        t.rows[i].push_back(it == vals.end() ? std::numeric_limits<double>::quiet_NaN() : it->second);
      }
    }
  }
  if (!left_out.empty()) {
    std::string what;
    for (const auto& [status, points] : left_out) {
      std::string pts;
      for (std::size_t i = 0; i < points.size() && i < 8; ++i) pts += (i ? "," : "") + std::to_string(points[i]);
      if (points.size() > 8) pts += ",...";
      what += fmt::format("{}{} {} (point {})", what.empty() ? "" : ", ", points.size(), status, pts);
    }
    std::cerr << fmt::format("hca: note: {}: using the {} runs with status ok; left out: {}\n", db, t.rows.size(), what);
  }
  if (t.rows.empty()) throw std::runtime_error(fmt::format("{}: no run with status ok yet", db));
  return t;
}

std::string study_output_prefix(const std::string& study, const std::string& name) {
  const fs::path dir = fs::path(study_db(study)).parent_path();
  if (!dir.empty()) fs::create_directories(dir);
  return (dir / name).string();
}

void record_study_fit(const std::string& study, const nlohmann::json& fit, const nlohmann::json& selection) {
  const std::string db = study_db(study);
  if (!sweep::writable_store(db)) {
    // A store read from a read-only place (an archive, another user's results): the fit is shown,
    // and said not to be recorded.
    std::cerr << fmt::format("hca: note: {} is read-only here: the fit is not recorded in it (no fit JSON next to "
                             "it either; --json FILE keeps the result)\n",
                             db);
    return;
  }
  const std::string name = selection.value("name", "fit-" + selection.value("law", std::string("law")));
  const fs::path json_path = fs::path(study_output_prefix(study, name + ".json"));
  {
    std::ofstream out(json_path);
    if (!out) throw std::runtime_error(fmt::format("{}: cannot write file", json_path.string()));
    out << fit.dump(2) << '\n';
  }
  sweep::Store store(db, sweep::Store::Mode::write);  // migrates a version-1 store (adds `fits`)
  const nlohmann::json& f = main_fit(fit);
  sweep::FitRecord r;
  r.law = fit.value("law", selection.value("law", std::string()));
  const nlohmann::json cols = f.value("columns", nlohmann::json::object());
  r.x_column = cols.value("x", std::string());
  r.y_column = cols.value("y", std::string());
  r.sigma_column = cols.value("sigma", std::string());
  if (r.law == "collapse" || r.law == "c_solid")
    r.x_column = "A_fluid C_solid (" + fit.value("best", std::string("?")) + ")";
  nlohmann::json sel = selection;
  sel["study"] = study;
  sel["store"] = db;
  if (sel.value("x", std::string()).empty()) sel["x"] = r.x_column;  // the columns the fit used
  if (sel.value("y", std::string()).empty()) sel["y"] = r.y_column;
  sel["statuses_used"] = {"ok"};
  sel["runs_by_status"] = status_counts(store);
  r.selection = sel;
  r.parameters = f.value("parameters", nlohmann::json::object());
  r.quality = f.value("quality", nlohmann::json::object());
  r.constrained = f.value("constrained", true);
  r.warnings = fit.value("warnings", nlohmann::json::array());
  r.n_points = r.quality.value("n_points", std::int64_t(0));
  r.code_version = hca::provenance().value("code_version", std::string("unknown"));
  r.json_file = json_path.filename().string();
  r.result = fit;
  const std::int64_t id = sweep::add_fit(store, r);
  // A note on stderr: stdout holds the fit (as a table, or as JSON with --json -).
  std::cerr << fmt::format("recorded fit {} in {} (table fits); wrote {}\n", id, db, json_path.string());
}

fit::CliHooks study_hooks() {
  fit::CliHooks h;
  h.load_study = load_study_table;
  h.record_fit = record_study_fit;
  h.output_prefix = study_output_prefix;
  return h;
}

}  // namespace hca::cli
