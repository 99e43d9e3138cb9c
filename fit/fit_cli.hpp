#pragma once
// Subcommands `hca fit` and `hca plot` (CSV input). The hca main calls hca::fit::add_cli(app).
#include <functional>
#include <string>

#include <CLI/CLI.hpp>

#include "fit/table.hpp"

namespace hca::fit {

struct CliHooks {
    /// If set, `fit` and `plot` also accept a positional STUDY argument; this loads its runs as a Table
    /// (e.g. from the sweep store). Either --data or STUDY must be given.
    std::function<Table(const std::string& study)> load_study;
};

/// Adds `fit` and `plot`. On bad input the callbacks print "hca fit: error: ..." to stderr and throw
/// CLI::RuntimeError(2), which CLI11_PARSE / app.exit() turn into exit status 2 without further output.
void add_cli(CLI::App& app, const CliHooks& hooks = {});

/// Parse "name=value" (for --fix); throws FitError.
std::pair<std::string, double> parse_fix(const std::string& s);
/// Parse "name=lo:hi" (for --bound); throws FitError.
std::pair<std::string, std::pair<double, double>> parse_bound(const std::string& s);

}  // namespace hca::fit
