#pragma once
// `hca report STUDY.toml`: results/<study>/report.md from the study's results store alone, with
// the figures (PNG + SVG), the fitted parameters with errors and a comparison with the paper.
// A report is a list of sections, each registered under the protocol (scene kind) whose runs it
// reads: the uniaxial ones (app/report_uniaxial.cpp: a Fig. 1 panel, strength against A_fluid at
// several rates; the post-failure contact laws; the Fig. 2 collapse across materials) and the shear
// ones (app/report_shear*.cpp: Figs. 4, 5/6 and 7, app/report_shear.hpp). Sections read the store
// only through sweep's query API (sweep/query.hpp).
#include <functional>
#include <map>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "fit/table.hpp"

namespace hca::cli {

struct ReportContext {
  std::string study;    // the STUDY.toml (or store) given
  std::string name;     // the study's name
  std::string db;       // results/<name>/study.sqlite
  std::string out_dir;  // results/<name>
  std::string protocol; // the scene kind of the runs in `table` (the section's protocol)
  fit::Table table;     // the `results` view, runs with status ok of that kind (app/study_table.hpp)
  std::map<std::string, std::map<long long, std::string>> text;  // text columns: column -> point -> value
  std::ostringstream md;                                         // the report's Markdown
  std::vector<std::string> figures;                              // files written (relative to out_dir)
  nlohmann::json summary = nlohmann::json::object();             // report.json: the numbers behind the text

  // The distinct values of a numeric column (sorted), and whether it varies over the runs.
  std::vector<double> distinct(const std::string& column) const;
  bool varies(const std::string& column) const { return distinct(column).size() > 1; }
  // The value of a text column at a table row ("" when absent).
  std::string text_at(const std::string& column, std::size_t row) const;
  std::vector<std::string> text_levels(const std::string& column) const;
  // Draws a figure from a spec for scripts/report_figures.py into out_dir/<stem>.{png,svg}.
  void figure(const std::string& stem, const nlohmann::json& spec, const std::string& caption);
};

// A section of the report. `write_report` offers it only the runs of its protocol: the context's
// table holds the runs with status ok whose resolved `scene.kind` is `protocol`; a section is not
// offered at all when the store has none. `applies` then decides from those runs whether it writes.
struct ReportSection {
  std::string protocol;  // the scene kind it belongs to: "uniaxial" or "shear" (engine/protocol.cpp)
  std::string name;      // e.g. "fig1": written as the section's anchor and in report.json
  std::function<bool(const ReportContext&)> applies;
  std::function<void(ReportContext&)> write;
};

// The registrations: each report file lists its sections, in the order they are written.
std::vector<ReportSection> uniaxial_report_sections();    // app/report_uniaxial.cpp: fig1, post_failure, fig2
std::vector<ReportSection> shear_fig4_report_sections();  // app/report_shear.cpp: fig4
std::vector<ReportSection> shear_fig5_report_sections();  // app/report_shear_fig5.cpp: fig5 (with Fig. 6)
std::vector<ReportSection> shear_fig7_report_sections();  // app/report_shear_fig7.cpp: fig7
std::vector<ReportSection> shear_facts_report_sections(); // app/report_shear_facts.cpp: facts (last: reads the others' numbers)

// Every section known to `hca report`, in the order they are written: the registrations above, in
// turn (app/report_sections.cpp; a new report file adds its registration there).
std::vector<ReportSection> report_sections();

void add_report_command(CLI::App& app);

// Markdown helpers shared by the sections.
std::string pm(double value, double error, double scale = 1.0, int digits = 4);  // "v ± e" (scaled)
std::string pct(double fraction, int digits = 2);                               // "+1.23 %"

}  // namespace hca::cli
