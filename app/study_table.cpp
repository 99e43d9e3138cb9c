// `hca fit STUDY` / `hca plot STUDY`: the results view of a study's store as a fit Table, and the
// record of each fit (JSON beside the store, a row of its `fits` table).
#include "app/study_table.hpp"

#include "engine/validity.hpp"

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
#include "sweep/query.hpp"
#include "sweep/runner.hpp"
#include "sweep/store.hpp"
#include "sweep/study.hpp"

namespace fs = std::filesystem;

namespace hca::cli {

namespace {

bool is_study_file(const std::string& s) { return fs::path(s).extension() == ".toml"; }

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
    throw InputError(SourceLoc{db, 0, 0}, "", "", fmt::format("no such results store (the store of {})", study),
                     fmt::format("the store of a study that has been swept (run `hca sweep {}` first), or the "
                                 "right store with --db PATH",
                                 study));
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
  const sweep::ResultsView v = sweep::results_view(store, sweep::RunSelection::all);
  int status_col = -1;
  int run_col = -1;
  std::vector<std::size_t> keep;
  for (std::size_t c = 0; c < v.columns.size(); ++c) {
    const std::string& name = v.columns[c];
    if (name == "status") status_col = static_cast<int>(c);
    if (name == "run_id") run_col = static_cast<int>(c);
    if (name == "run_id" || name == "status" || name == "message") continue;
    keep.push_back(c);
    t.columns.push_back(name);
  }
  std::map<std::string, std::vector<std::int64_t>> left_out;  // status -> points
  std::vector<std::string> row_runs;                          // run id of each kept row
  for (const std::vector<sweep::Cell>& cells : v.rows) {
    const std::string status = status_col >= 0 ? cells[status_col].text() : "ok";
    if (status != "ok") {
      left_out[status].push_back(cells[0].integer());
      continue;
    }
    std::vector<double> row;
    row.reserve(keep.size());
    for (std::size_t c : keep) row.push_back(cells[c].number());
    t.rows.push_back(std::move(row));
    row_runs.push_back(run_col >= 0 ? cells[run_col].text() : std::string());
  }
  // Every numeric key of each run's stored resolved scene that is not swept becomes a column too
  // (e.g. the material constants that `fit --law collapse` needs): the store alone is enough.
  {
    std::map<std::string, nlohmann::json> scene_of;  // run id -> resolved scene
    for (sweep::StoredRun& r : sweep::study_runs(store, sweep::RunSelection::ok))
      scene_of[r.run_id] = std::move(r.scene);
    std::map<std::string, std::map<std::size_t, double>> extra;  // key -> row -> value
    for (std::size_t i = 0; i < row_runs.size(); ++i) {
      const auto it = scene_of.find(row_runs[i]);
      if (it == scene_of.end()) continue;
      const nlohmann::json& scene = it->second;
      if (scene.is_object())
        for (const auto& [k, val] : scene.items())
          if (val.is_number() && std::find(t.columns.begin(), t.columns.end(), k) == t.columns.end())
            extra[k][i] = val.get<double>();
    }
    for (const auto& [k, vals] : extra) {
      t.columns.push_back(k);
      for (std::size_t i = 0; i < t.rows.size(); ++i) {
        const auto it = vals.find(i);
        t.rows[i].push_back(it == vals.end() ? std::numeric_limits<double>::quiet_NaN() : it->second);
      }
    }
  }
  // Values beyond the model's measured validity (engine/validity.hpp), from each run's stored scene:
  // marked per outcome column, so that fits leave them out (fit::Table::outside_validity).
  {
    std::map<std::string, nlohmann::json> scene_of;
    for (sweep::StoredRun& r : sweep::study_runs(store, sweep::RunSelection::ok)) scene_of[r.run_id] = std::move(r.scene);
    std::map<std::string, std::size_t> runs_by_flag;  // "inertia:peak (strength_Pa, strain_at_peak)" -> runs
    for (std::size_t i = 0; i < row_runs.size(); ++i) {
      const auto it = scene_of.find(row_runs[i]);
      if (it == scene_of.end() || !it->second.is_object()) continue;
      for (const ValidityFlag& f : validity_flags(it->second)) {
        ++runs_by_flag[fmt::format("{} ({}; {})", f.name, fmt::join(f.outcomes, ", "), f.text)];
        for (const auto& col : f.outcomes) {
          if (!t.has(col)) continue;
          auto& mask = t.outside_validity[col];
          mask.resize(t.rows.size(), false);
          mask[i] = true;
        }
      }
    }
    for (const auto& [what, n] : runs_by_flag)
      std::cerr << fmt::format("hca: note: {} of {} runs in {} are beyond the model's measured validity: {}; fits "
                               "leave those values out (--include-outside-validity keeps them)\n",
                               n, t.rows.size(), db, what);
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
  sel["runs_by_status"] = sweep::status_counts(store);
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
