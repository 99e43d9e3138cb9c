// `hca report STUDY.toml`: the study's report from its results store alone (app/report.hpp).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>

#include <fmt/format.h>

#include "app/report.hpp"
#include "app/study_table.hpp"
#include "engine/params.hpp"
#include "engine/run.hpp"
#include "fit/error.hpp"
#include "fit/plot.hpp"
#include "sweep/inspect.hpp"
#include "sweep/query.hpp"
#include "sweep/study.hpp"

namespace fs = std::filesystem;

namespace hca::cli {

std::vector<double> ReportContext::distinct(const std::string& column) const {
  std::vector<double> v;
  if (!table.has(column)) return v;
  for (double x : table.column(column))
    if (std::isfinite(x)) v.push_back(x);
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end(), [](double a, double b) { return std::abs(a - b) <= 1e-12 * std::abs(a); }),
          v.end());
  return v;
}

std::string ReportContext::text_at(const std::string& column, std::size_t row) const {
  const auto c = text.find(column);
  if (c == text.end() || !table.has("point")) return "";
  const auto p = c->second.find(static_cast<long long>(table.column("point")[row]));
  return p == c->second.end() ? "" : p->second;
}

std::vector<std::string> ReportContext::text_levels(const std::string& column) const {
  std::set<std::string> s;
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    const std::string v = text_at(column, i);
    if (!v.empty()) s.insert(v);
  }
  return {s.begin(), s.end()};
}

void ReportContext::figure(const std::string& stem, const nlohmann::json& spec, const std::string& caption) {
  const fs::path prefix = fs::path(out_dir) / stem;
  const fs::path spec_file = prefix.string() + ".figure.json";
  {
    std::ofstream out(spec_file);
    if (!out) throw std::runtime_error(fmt::format("{}: cannot write file", spec_file.string()));
    out << spec.dump(1) << '\n';
  }
  const fs::path script = fit::script_path("report_figures.py");
  if (!fs::exists(script)) throw std::runtime_error(fmt::format("report: figure script not found: {}", script.string()));
  const std::string cmd = fmt::format("'{}' '{}' '{}' '{}'", fit::python_with_matplotlib(), script.string(),
                                      spec_file.string(), prefix.string());
  if (std::system(cmd.c_str()) != 0)
    throw std::runtime_error(fmt::format("report: the figure script failed: {}", cmd));
  figures.push_back(stem + ".png");
  figures.push_back(stem + ".svg");
  md << fmt::format("![{}]({}.png)\n\n*{}* ([SVG]({}.svg))\n\n", caption, stem, caption, stem);
}

std::string pm(double value, double error, double scale, int digits) {
  if (!std::isfinite(error)) return fmt::format("{:.{}g} (undetermined)", value / scale, digits);
  return fmt::format("{:.{}g} ± {:.2g}", value / scale, digits, error / scale);
}

std::string pct(double fraction, int digits) { return fmt::format("{:+.{}f} %", 100.0 * fraction, digits); }

namespace {

// Text columns of the results view (e.g. solid.post_failure): point -> value, runs with status ok.
std::map<std::string, std::map<long long, std::string>> text_columns(const sweep::Store& store) {
  std::map<std::string, std::map<long long, std::string>> m;
  const sweep::ResultsView v = sweep::results_view(store, sweep::RunSelection::ok);
  for (const auto& row : v.rows)
    for (std::size_t c = 1; c < v.columns.size(); ++c) {
      const std::string& name = v.columns[c];
      if (name == "run_id" || name == "status" || name == "message" || !row[c].is_text()) continue;
      m[name][row[0].integer()] = row[c].text();
    }
  return m;
}

// The header: what was run, by whom (code and model version), how long it took.
void write_header(ReportContext& c, const sweep::Store& store) {
  std::string description;
  if (fs::path(c.study).extension() == ".toml") try {
      description = sweep::read_study(c.study).description;
    } catch (const std::exception&) {
      // the study file cannot be read now: the store alone is used
    }
  const std::map<std::string, std::int64_t> by_status = sweep::status_counts(store);
  const sweep::RunTotals totals = sweep::ok_run_totals(store);
  const double cpu_s = totals.wall_s_sum, span_s = totals.span_s;
  const std::string model = totals.model_version.value_or("?"), code = totals.code_version.value_or("?");
  const std::int64_t sessions = sweep::session_count(store);
  std::string statuses;
  for (const auto& [k, v] : by_status) statuses += fmt::format("{}{} {}", statuses.empty() ? "" : ", ", v, k);
  std::string why;  // the messages of the runs that did not end ok
  for (const sweep::FailureGroup& g : sweep::failure_groups(store))
    why += fmt::format("  - {} × {}: {} (points {}–{})\n", g.count, g.status, g.message, g.first_point,
                       g.last_point);
  c.md << fmt::format("# Report: {}\n\n", c.name);
  if (!description.empty()) c.md << description << "\n\n";
  c.md << fmt::format(
      "Written by `hca report {}` from the results store `{}` alone (model {}, code {}).\n\n"
      "- Runs: {}.\n{}"
      "- Time: {:.0f} s of run wall time summed over the runs; {:.0f} s from the first run's start to the last "
      "run's end ({} sweep session{}, so this includes any pause between sessions).\n\n",
      c.study, c.db, model, code, statuses, why, cpu_s, span_s, sessions, sessions == 1 ? "" : "s");
  c.summary["runs_by_status"] = by_status;
  c.summary["run_wall_s_sum"] = cpu_s;
  c.summary["wall_span_s"] = span_s;
  c.summary["model_version"] = model;
  c.summary["code_version"] = code;
}

// The table's rows whose run is of scene kind `kind` (the table's columns kept).
fit::Table rows_of_kind(const fit::Table& table, const std::map<long long, std::string>& kind_at,
                        const std::string& kind) {
  fit::Table t;
  t.columns = table.columns;
  t.source = table.source;
  const std::vector<double> point = table.column("point");
  for (std::size_t i = 0; i < table.rows.size(); ++i)
    if (const auto k = kind_at.find(static_cast<long long>(point[i])); k != kind_at.end() && k->second == kind) {
      t.rows.push_back(table.rows[i]);
      if (i < table.lines.size()) t.lines.push_back(table.lines[i]);
      for (const auto& [col, mask] : table.outside_validity) {  // the flags travel with their rows
        auto& m = t.outside_validity[col];
        m.push_back(i < mask.size() && mask[i]);
      }
    }
  return t;
}

void write_report(const std::string& study) {
  ReportContext c;
  c.study = study;
  c.db = study_db(study);
  c.name = fs::path(study).extension() == ".toml" ? sweep::study_name_of(study)
                                                   : fs::path(c.db).parent_path().filename().string();
  c.out_dir = fs::path(c.db).parent_path().string();
  const fit::Table all = load_study_table(study);
  std::map<long long, std::string> kind_at;  // point -> scene kind of its run (status ok)
  {
    sweep::Store store(c.db, sweep::Store::Mode::read);
    c.text = text_columns(store);
    for (const sweep::StoredRun& r : sweep::study_runs(store, sweep::RunSelection::ok)) kind_at[r.point] = r.kind;
    write_header(c, store);
  }
  // Values beyond the model's measured validity: every section's fit leaves them out (the table's
  // flags, fit::Table::outside_validity); say how many.
  for (const auto& [col, mask] : all.outside_validity) {
    const auto n = std::count(mask.begin(), mask.end(), true);
    if (n == 0) continue;
    c.summary["outside_validity"][col] = n;
    c.md << fmt::format("**Outside the model's validity:** {} of {} runs have their `{}` beyond the measured "
                        "validity (docs/model.md, \"The validity envelope\"); the fits leave those values "
                        "out.\n\n",
                        n, all.rows.size(), col);
  }
  int written = 0;
  std::map<std::string, fit::Table> by_kind;  // the runs offered to each protocol's sections
  for (const ReportSection& s : report_sections()) {
    auto t = by_kind.find(s.protocol);
    if (t == by_kind.end()) t = by_kind.emplace(s.protocol, rows_of_kind(all, kind_at, s.protocol)).first;
    if (t->second.rows.empty()) continue;
    c.protocol = s.protocol;
    c.table = t->second;
    if (!s.applies(c)) continue;
    s.write(c);
    c.summary["sections"].push_back(s.name);
    ++written;
  }
  if (written == 0)
    c.md << "No section of the report applies to these runs (known kinds: a Fig. 1 panel of strength against "
            "A_fluid, the post-failure contact laws, the Fig. 2 collapse across materials, the shear Figs. 4, 5 and 7).\n";
  c.summary["figures"] = c.figures;
  const fs::path md = fs::path(c.out_dir) / "report.md", js = fs::path(c.out_dir) / "report.json";
  {
    std::ofstream out(md);
    if (!out) throw std::runtime_error(fmt::format("{}: cannot write file", md.string()));
    out << c.md.str();
  }
  {
    std::ofstream out(js);
    if (!out) throw std::runtime_error(fmt::format("{}: cannot write file", js.string()));
    out << c.summary.dump(2) << '\n';
  }
  std::cout << fmt::format("wrote {} ({} section{}, {} figure files) and {}\n", md.string(), written,
                           written == 1 ? "" : "s", c.figures.size(), js.string());
}

}  // namespace

void add_report_command(CLI::App& app) {
  auto study = std::make_shared<std::string>();
  CLI::App* r = app.add_subcommand(
      "report", "write results/<study>/report.md (figures, fits with errors, the paper's values) from the store");
  r->add_option("study", *study, "study file (its store results/<name>/study.sqlite is read) or a store")->required();
  r->callback([study] {
    try {
      write_report(*study);
    } catch (const fit::FitError& e) {
      std::cerr << "hca report: error: " << e.what() << "\n";
      throw CLI::RuntimeError(2);
    } catch (const InputError& e) {
      std::cerr << "hca report: error: " << e.what() << "\n";
      throw CLI::RuntimeError(2);
    } catch (const std::runtime_error& e) {
      std::cerr << "hca report: error: " << e.what() << "\n";
      throw CLI::RuntimeError(1);
    }
  });
}

}  // namespace hca::cli
