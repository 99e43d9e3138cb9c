// hca: the toolkit's one executable. Subcommands: run (one scene); more are added by sweep/ and
// fit/.
#include <CLI/CLI.hpp>
#include <iostream>

#include "app/commands.hpp"
#include "engine/params.hpp"
#ifdef HCA_HAVE_SWEEP
#include "sweep/sweep_cli.hpp"
#endif
#ifdef HCA_HAVE_FIT
#include "fit/fit_cli.hpp"
#endif
#ifdef HCA_HAVE_STUDY_FIT
#include "app/study_table.hpp"
#endif

int main(int argc, char** argv) {
  CLI::App app{"hca: strength of fluid-saturated brittle materials by hybrid cellular automata"};
  app.require_subcommand(1);
  hca::cli::add_run_command(app);
  hca::cli::add_params_command(app);
#ifdef HCA_HAVE_SWEEP
  hca::sweep::add_cli(app);
#endif
#ifdef HCA_HAVE_STUDY_FIT
  hca::fit::add_cli(app, hca::cli::study_hooks());  // fit/plot also take a STUDY.toml (its results store)
#elif defined(HCA_HAVE_FIT)
  hca::fit::add_cli(app);
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const hca::InputError& e) {
    std::cerr << "hca: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "hca: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
