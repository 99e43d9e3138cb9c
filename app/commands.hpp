#pragma once
// Subcommands of the `hca` executable. Each adds itself to the CLI11 app; errors of bad input are
// hca::InputError (exit 2), other failures std::exception (exit 1).
#include <CLI/CLI.hpp>

namespace hca::cli {
void add_run_command(CLI::App& app);
void add_params_command(CLI::App& app);
void add_calibrate_command(CLI::App& app);  // calib/: only with sweep/ and fit/ (HCA_HAVE_CALIBRATE)
}  // namespace hca::cli
