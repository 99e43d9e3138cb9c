// `hca calibrate CALIB.toml`: fit scene keys of the engine to a measured table (calib/, docs/calibrate.md).
#include <thread>

#include "app/commands.hpp"
#include "calib/calibrate.hpp"

namespace hca::cli {

void add_calibrate_command(CLI::App& app) {
  auto o = std::make_shared<calib::CalibrateOptions>();
  auto* c = app.add_subcommand("calibrate",
                               "fit scene keys to a measured table (every engine run through a study store; resumes)");
  c->add_option("calibration", o->file, "calibration file (TOML, docs/calibrate.md)")->required();
  c->add_option("-j,--jobs", o->jobs, "engine runs at a time (default: all cores)")
      ->check(CLI::Range(1, 100000).description("N >= 1"));
  c->add_option("--db", o->db, "study store (default results/<name>/study.sqlite)");
  c->add_option("--out", o->out_dir, "folder of calibration.json and the figure (default: the store's folder)");
  c->add_option("--method", o->method, "override the file's method")->check(CLI::IsMember({"bobyqa", "surrogate"}));
  c->add_flag("-q,--quiet", o->quiet, "no progress output");
  auto no_plot = std::make_shared<bool>(false);
  c->add_flag("--no-plot", *no_plot, "do not draw calibration.png");
  c->callback([o, no_plot, c] {
    calib::CalibrateOptions opt = *o;
    if (c->count("--jobs") == 0) opt.jobs = int(std::max(1u, std::thread::hardware_concurrency()));
    opt.plot = !*no_plot;
    const int rc = calib::run_calibrate(opt);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace hca::cli
