// `hca run SCENE.toml [--set key=value]... [--out DIR] [--fields [--snapshot-strains S,...]] [-q]`:
// one scene, its record and its curve (and, with --fields, its element fields in HDF5 + XDMF).
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <iostream>

#include "app/commands.hpp"
#include "engine/params.hpp"
#include "engine/protocol.hpp"
#include "engine/run.hpp"
#include "engine/validity.hpp"
#include "engine/scene.hpp"
#ifdef HCA_HAVE_SWEEP
#include "sweep/fields.hpp"
#endif

namespace hca::cli {

void add_run_command(CLI::App& app) {
  struct Args {
    std::string scene_file;
    std::vector<std::string> sets;
    std::string out = "out/run";
    bool quiet = false;
    bool fields = false;
    std::vector<double> snapshot_strains;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("run", "run one scene file and write summary.json and series.csv");
  cmd->add_option("scene", args->scene_file, "scene file (TOML)")->required();
  cmd->add_option("--set", args->sets, "override a parameter: key=value (repeatable)");
  cmd->add_option("--out", args->out, "output directory")->capture_default_str();
  cmd->add_flag("-q,--quiet", args->quiet, "print only the outcome line (no stage list, no progress)");
#ifdef HCA_HAVE_SWEEP
  cmd->add_flag("--fields", args->fields,
                "also write the element fields to DIR/fields.h5 (+ fields.xmf for ParaView): "
                "snapshots at the requested strains, at the peak and at the end");
  cmd->add_option("--snapshot-strains", args->snapshot_strains,
                  "with --fields: strains (loading sense, ascending) to snapshot at")
      ->delimiter(',');
#endif
  cmd->callback([args] {
    if (args->out.empty())
      throw InputError(SourceLoc{"--out", 0, 0}, "--out", "\"\"", "an empty output directory",
                       "a directory path (default out/run)");
    for (std::size_t k = 0; k < args->snapshot_strains.size(); ++k)
      if (!(args->snapshot_strains[k] > 0) ||
          (k > 0 && !(args->snapshot_strains[k] > args->snapshot_strains[k - 1])))
        throw InputError(SourceLoc{"--snapshot-strains", 0, 0}, "--snapshot-strains",
                         fmt::format("{}", args->snapshot_strains[k]),
                         "strains must be positive and ascending", "e.g. 0.001,0.002");
    if (!args->snapshot_strains.empty() && !args->fields)
      throw InputError(SourceLoc{"--snapshot-strains", 0, 0}, "--snapshot-strains", "",
                       "snapshots are written with --fields only", "add --fields");
    ParamSet params = read_scene_file(args->scene_file);
    for (const auto& s : args->sets) apply_override(params, s, "--set " + s);
    if (params.values().empty() && !params.has_table("fluid"))
      throw InputError(SourceLoc{args->scene_file, 0, 0}, "", "",
                       "the scene is empty (no key in the file, no --set): every parameter would "
                       "take its default",
                       "at least one key, e.g. [scene] kind = \"uniaxial\" for the default scene");
    refuse_fluid_keys_on_dry_scene(params);
    const Scene scene = resolve_scene(params);
    {  // the output folder, checked before the run (not after it, with a raw filesystem error);
       // not created here: a run refused at set-up writes nothing
      std::error_code ec;
      const std::filesystem::path out = std::filesystem::absolute(args->out, ec);
      const std::string allowed = "a folder to write summary.json and series.csv into (created if missing)";
      if (std::filesystem::exists(out, ec) && !std::filesystem::is_directory(out, ec))
        throw InputError(SourceLoc{"--out", 0, 0}, "--out", args->out, "this is a file, not a folder", allowed);
      for (auto up = out.parent_path(); !up.empty(); up = up.parent_path()) {
        if (std::filesystem::exists(up, ec)) {
          if (!std::filesystem::is_directory(up, ec))
            throw InputError(SourceLoc{"--out", 0, 0}, "--out", args->out,
                             "the folder cannot be created: " + up.string() + " is a file, not a folder", allowed);
          break;
        }
        if (up == up.parent_path()) break;
      }
    }
    RunOptions opt;
    opt.out_dir = args->out;
    opt.print_stages = !args->quiet;
#ifdef HCA_HAVE_SWEEP
    std::vector<FieldSnapshot> snaps;
    if (args->fields) {
      opt.snapshot_strains = args->snapshot_strains;
      opt.snapshot_at_peak = true;
      opt.on_snapshot = [&snaps](FieldSnapshot s) { snaps.push_back(std::move(s)); };
    }
#endif
    // a progress line on a terminal: strain, stress, steps/s and the time left to the run's
    // strain (or time) limit at the current pace
    const bool progress = !args->quiet && isatty(STDERR_FILENO);
    if (progress) {
      const double max_strain = scene.limits.max_strain, max_time = scene.limits.max_time_s;
      opt.on_progress = [max_strain, max_time](const RunOptions::Progress& p) {
        const double frac = max_time > 0 ? p.time_s / max_time : p.strain / max_strain;
        const double eta = frac > 0 ? p.wall_s * (1 - frac) / frac : NAN;
        std::cerr << fmt::format("\r  strain {:.4f} %  stress {:.3f} MPa  {:.3g} steps/s  "
                                 "ETA to the {} limit {:.0f} s   ",
                                 100 * p.strain, p.stress / 1e6, p.steps_per_s,
                                 max_time > 0 ? "time" : "strain", eta)
                  << std::flush;
      };
    }
    const RunResult r = run_scene(scene, opt);
    if (progress) std::cerr << "\r" << std::string(100, ' ') << "\r";
    std::string wrote = fmt::format("{0}/summary.json and {0}/series.csv", args->out);
#ifdef HCA_HAVE_SWEEP
    if (args->fields) {
      const std::filesystem::path h5 = std::filesystem::path(args->out) / "fields.h5";
      sweep::write_fields(h5, snaps,
                          {{"run_id", r.summary["run_id"]},
                           {"model_version", kModelVersion},
                           {"code_version", r.summary["provenance"].value("code_version", "")},
                           {"scene", scene.resolved.dump()}},
                          r.profiles);
      wrote += fmt::format(", {} and fields.xmf ({} snapshots)", h5.string(), snaps.size());
    }
#endif
    const auto& o = r.outcomes;
    auto show = [](const nlohmann::json& v, double scale) {
      return v.is_number() ? fmt::format("{:.4f}", v.get<double>() * scale) : std::string("n/a");
    };
    // A strength is the peak of a run that ended ok; any other run gives only the largest stress
    // it reached. No first failure: no pair broke.
    const std::optional<StatusClass> cls = status_class(r.status);
    const bool ok = cls == StatusClass::finished;
    // an outcome beyond a measured limit of the model says so (engine/validity.hpp)
    const std::vector<ValidityFlag> flags = validity_flags(scene.resolved);
    auto flagged = [&](const char* outcome) {
      std::string s;
      for (const auto& f : flags)
        if (std::find(f.outcomes.begin(), f.outcomes.end(), outcome) != f.outcomes.end())
          s += (s.empty() ? " (outside validity: " : "; ") + f.text;
      return s.empty() ? s : s + ")";
    };
    const std::string first = o["first_failure_stress_Pa"].is_number()
                                  ? "first failure " + show(o["first_failure_stress_Pa"], 1e-6) + " MPa" +
                                        flagged("first_failure_stress_Pa")
                                  : std::string("no pair broke");
    std::cout << fmt::format(
        "status {} ({}); {} {} MPa{} at strain {} %; {}; {} steps, {:.2f} s, {:.3g} element-steps/s\nwrote {}\n",
        r.status, r.message, ok ? "strength" : "largest stress (not a strength)", show(o["strength_Pa"], 1e-6),
        flagged("strength_Pa"), show(o["strain_at_peak"], 100), first, o["steps"].get<std::int64_t>(),
        o["wall_s"].get<double>(), o["element_steps_per_s"].get<double>(), wrote);
    // Exit codes (README "Exit codes"): finished 0; not_fitted (a limit, or a stop that is no strength) 0 with a
    // note; failed (or a status without a class) 1.
    if (cls == StatusClass::not_fitted)
      std::cerr << fmt::format("hca run: note: status {} ({}): its largest stress is not a strength (fits leave "
                               "it out)\n",
                               r.status, status_meaning(r.status));
    else if (!ok)
      throw std::runtime_error(fmt::format("the run failed: status {} ({})", r.status, r.message));
  });
}

}  // namespace hca::cli
