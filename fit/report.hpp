#pragma once
// JSON and terminal-table output of a FitResult (schema in docs/fit.md).
#include <string>

#include <nlohmann/json.hpp>

#include "fit/fit_law.hpp"

namespace hca::fit {

/// {"law", "parameters": {name: {value, stderr, fixed, at_bound}}, "quality": {r2, chi2, reduced_chi2, aic, bic,
///  n_points, n_free}, "correlation": {name: {name: r}}, "starts": {...}, "constrained", "warnings", ...}
/// Non-finite numbers become null.
nlohmann::json to_json(const FitResult& result);

/// Inverse of to_json for what plotting needs (law, parameters, quality, constrained, warnings).
FitResult result_from_json(const nlohmann::json& j);

/// Human-readable table for the terminal.
std::string format_table(const FitResult& result);

}  // namespace hca::fit
