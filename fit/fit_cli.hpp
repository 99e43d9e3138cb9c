#pragma once
// Subcommands `hca fit` and `hca plot` (CSV input, or a study through CliHooks). The hca main calls hca::fit::add_cli(app).
#include <functional>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "fit/table.hpp"

namespace hca::fit {

struct CliHooks {
    /// If set, `fit` and `plot` also accept a positional STUDY argument; this loads its runs as a Table
    /// (e.g. from the sweep store). Either --data or STUDY must be given.
    std::function<Table(const std::string& study)> load_study;
    /// If set, called after `hca fit STUDY ...` succeeded, with the fit's JSON (as --json writes it) and the
    /// data selection (law, columns, --fix, --bound, seeds, ...): records the fit, e.g. as a row of the study
    /// store's `fits` table and as results/<study>/fit-<law>.json. Its exceptions are reported like bad input.
    std::function<void(const std::string& study, const nlohmann::json& fit, const nlohmann::json& selection)>
        record_fit;
    /// If set, the output prefix of `hca plot STUDY ...` when --out is not given (`name` = "fit_<law>" or
    /// "fit_<law>_<y column>"), e.g. results/<study>/<name>.
    std::function<std::string(const std::string& study, const std::string& name)> output_prefix;
};

/// Adds `fit` and `plot`. On bad input the callbacks print "hca fit: error: ..." to stderr and throw
/// CLI::RuntimeError(2), which CLI11_PARSE / app.exit() turn into exit status 2 without further output.
void add_cli(CLI::App& app, const CliHooks& hooks = {});

/// Parse "name=value" (for --fix); throws FitError.
std::pair<std::string, double> parse_fix(const std::string& s);
/// Parse "name=lo:hi" (for --bound); throws FitError.
std::pair<std::string, std::pair<double, double>> parse_bound(const std::string& s);

}  // namespace hca::fit
