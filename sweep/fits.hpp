#pragma once
// The `fits` table of a study's store (schema version 2): one row per strength-law fit made from
// the study's runs (`hca fit STUDY.toml ...`). The fitter itself lives in fit/; this API only
// stores and lists what it produced, as JSON, so sweep/ does not depend on fit/.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sweep/store.hpp"

namespace hca::sweep {

struct FitRecord {
  std::int64_t id = 0;        // assigned by add_fit
  std::string created_at;     // UTC, ISO 8601 (filled by add_fit when empty)
  std::string law;            // "logistic", "dilatancy", "shear", "collapse"
  std::string x_column, y_column, sigma_column;
  nlohmann::json selection;   // the data selection: statuses used, runs used/excluded, fix, bound, ...
  nlohmann::json parameters;  // {name: {value, stderr, fixed, at_bound}} (the fit JSON's "parameters")
  nlohmann::json quality;     // {r2, chi2, reduced_chi2, aic, bic, n_points, n_free}
  bool constrained = true;
  nlohmann::json warnings = nlohmann::json::array();
  std::int64_t n_points = 0;
  std::string design_hash;    // the study's design when the fit was made (filled by add_fit)
  std::string code_version;
  std::string json_file;      // where the fit JSON was written (relative to the store's folder)
  nlohmann::json result;      // the whole fit JSON
};

// Appends a fit (in one transaction) and returns its id. The store must be open for writing.
std::int64_t add_fit(Store& store, FitRecord record);
// All fits, oldest first.
std::vector<FitRecord> list_fits(Store& store);

}  // namespace hca::sweep
