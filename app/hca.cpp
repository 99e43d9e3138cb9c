// hca: the toolkit's one executable. Subcommands: run (one scene), params; more are added by
// sweep/ and fit/. Exit codes (README "Exit codes"): 0 done, 1 a run failed (`hca run`), a sweep
// aborted, a merge of different studies or I/O failed, 2 bad input, a missing store or a usage
// error (the subcommand's usage follows the message).
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <functional>
#include <iostream>
#include <utility>

#include "app/commands.hpp"
#include "engine/params.hpp"
#include "engine/run.hpp"
#include "engine/scene.hpp"
#ifdef HCA_HAVE_SWEEP
#include "sweep/sweep_cli.hpp"
#endif
#ifdef HCA_HAVE_FIT
#include "fit/fit_cli.hpp"
#endif
#ifdef HCA_HAVE_STUDY_FIT
#include "app/report.hpp"
#include "app/study_table.hpp"
#endif

namespace {

// The deepest subcommand named on the command line ("" for none) and its usage.
std::string command_path(const CLI::App& app) {
  std::string path = "hca";
  const CLI::App* a = &app;
  while (!a->get_subcommands().empty()) {
    a = a->get_subcommands().front();
    path += " " + a->get_name();
  }
  return path;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hca: strength of fluid-saturated brittle materials by hybrid cellular automata"};
  app.name("hca");
  const auto prov = hca::provenance();
  app.set_version_flag("--version", fmt::format("hca {} (model {})", prov.value("code_version", std::string("unknown")),
                                                hca::kModelVersion));
  app.require_subcommand(1);
  app.footer("Exit codes (README \"Exit codes\"): 0 done (a sweep whose runs failed included; `hca run` of a run\n"
             "that ended ok or at a limit), 1 `hca run` of a failed run, policy abort, a merge of different\n"
             "studies (or I/O), 2 bad input, a missing store, an output path that cannot be written, or usage.\n"
             "`hca COMMAND --help` shows a command's options.");
  hca::cli::add_run_command(app);
  hca::cli::add_params_command(app);
#ifdef HCA_HAVE_SWEEP
  hca::sweep::add_cli(app);
#endif
#ifdef HCA_HAVE_STUDY_FIT
  hca::fit::add_cli(app, hca::cli::study_hooks());  // fit/plot also take a STUDY.toml (its results store)
  hca::cli::add_report_command(app);                // report STUDY.toml: results/<study>/report.md
#elif defined(HCA_HAVE_FIT)
  hca::fit::add_cli(app);
#endif
#ifdef HCA_HAVE_CALIBRATE
  hca::cli::add_calibrate_command(app);
#endif
  if (argc <= 1) {  // bare `hca`: what it can do
    std::cout << app.help();
    return 0;
  }
  if (const std::string first = argv[1]; !first.empty() && first[0] != '-') {
    bool known = false;
    for (const CLI::App* sub : std::as_const(app).get_subcommands(std::function<bool(const CLI::App*)>())) known = known || sub->check_name(first);
    if (!known) {
      std::cerr << "hca: error: unknown command '" << first << "'\n\n" << app.help();
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::RuntimeError& e) {
    return e.get_exit_code();  // a command's own status (its message is already out)
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    // A usage error: a missing argument, an unknown subcommand or option, a value of the wrong
    // type (--jobs many): the message, then the usage of the command it concerns.
    std::cerr << command_path(app) << ": error: " << e.what() << "\n\n" << app.help();
    return 2;
  } catch (const hca::InputError& e) {
    std::cerr << "hca: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "hca: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
