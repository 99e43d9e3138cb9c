// `hca run SCENE.toml [--set key=value]... [--out DIR]`: one scene, its record and its curve.
#include <fmt/format.h>

#include <iostream>

#include "app/commands.hpp"
#include "engine/params.hpp"
#include "engine/run.hpp"
#include "engine/scene.hpp"

namespace hca::cli {

void add_run_command(CLI::App& app) {
  struct Args {
    std::string scene_file;
    std::vector<std::string> sets;
    std::string out = "out/run";
    bool quiet = false;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("run", "run one scene file and write summary.json and series.csv");
  cmd->add_option("scene", args->scene_file, "scene file (TOML)")->required();
  cmd->add_option("--set", args->sets, "override a parameter: key=value (repeatable)");
  cmd->add_option("--out", args->out, "output directory")->capture_default_str();
  cmd->add_flag("--quiet", args->quiet, "print only the outcome line");
  cmd->callback([args] {
    ParamSet params = read_scene_file(args->scene_file);
    for (const auto& s : args->sets) apply_override(params, s, "--set " + s);
    const Scene scene = resolve_scene(params);
    RunOptions opt;
    opt.out_dir = args->out;
    opt.print_stages = !args->quiet;
    const RunResult r = run_scene(scene, opt);
    const auto& o = r.outcomes;
    auto show = [](const nlohmann::json& v, double scale) {
      return v.is_number() ? fmt::format("{:.4f}", v.get<double>() * scale) : std::string("n/a");
    };
    std::cout << fmt::format(
        "status {} ({}); strength {} MPa at strain {} %; first failure {} MPa; {} steps, {:.2f} s, "
        "{:.3g} element-steps/s\nwrote {}/summary.json and {}/series.csv\n",
        r.status, r.message, show(o["strength_Pa"], 1e-6), show(o["strain_at_peak"], 100),
        show(o["first_failure_stress_Pa"], 1e-6), o["steps"].get<std::int64_t>(),
        o["wall_s"].get<double>(), o["element_steps_per_s"].get<double>(), args->out, args->out);
    if (r.status == "unstable") throw std::runtime_error("run unstable: " + r.message);
  });
}

}  // namespace hca::cli
