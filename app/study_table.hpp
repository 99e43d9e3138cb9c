#pragma once
// The bridge between a study's results store (sweep/) and the strength-law fitter (fit/):
// `hca fit STUDY.toml ...` and `hca plot STUDY.toml ...`. Built only with both HCA_BUILD_FIT and
// HCA_BUILD_SWEEP.
#include <string>

#include <nlohmann/json.hpp>

#include "fit/fit_cli.hpp"
#include "fit/table.hpp"

namespace hca::cli {

// The store of a study: STUDY.toml -> results/<name>/study.sqlite (relative to the current
// directory, as `hca sweep` writes it); any other path is taken as the database itself.
std::string study_db(const std::string& study);

// The study's `results` view as a fit Table: one row per run whose status is "ok" (failed,
// pending and unfinished runs are left out, with a note on stderr), one column per numeric column
// of the view (point, the swept keys with their dots, every outcome). Throws on a missing store.
fit::Table load_study_table(const std::string& study);

// Writes the fit JSON next to the store (<db folder>/<selection.name>.json) and appends a row to
// the store's `fits` table (takes the store's writer lock; fails while a sweep writes it).
void record_study_fit(const std::string& study, const nlohmann::json& fit, const nlohmann::json& selection);

// <db folder>/<name> (the folder is created): where `hca plot STUDY` writes without --out.
std::string study_output_prefix(const std::string& study, const std::string& name);

// The three together, for hca::fit::add_cli.
fit::CliHooks study_hooks();

}  // namespace hca::cli
