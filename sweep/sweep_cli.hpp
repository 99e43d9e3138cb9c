#pragma once
// Subcommands of sweep/: `hca sweep`, `hca status`, `hca merge`, `hca export`. The hca main calls
// hca::sweep::add_cli(app). Bad input throws hca::InputError (exit 2 in main); a sweep stopped by
// policy abort exits 1 (CLI::RuntimeError).
#include <CLI/CLI.hpp>

namespace hca::sweep {
void add_cli(CLI::App& app);
}  // namespace hca::sweep
