#include "sweep/sweep_cli.hpp"

#include <filesystem>
#include <thread>

#include "engine/params.hpp"
#include "engine/protocol.hpp"
#include "sweep/inspect.hpp"
#include "sweep/runner.hpp"
#include "sweep/store.hpp"

namespace hca::sweep {

void add_cli(CLI::App& app) {
  {
    struct Args {
      std::string study, shard, db;
      std::vector<std::string> reuse;
      int jobs = 0;
      bool dry = false, force = false, rerun_failed = false, quiet = false;
    };
    auto a = std::make_shared<Args>();
    auto* c = app.add_subcommand("sweep", "run every point of a study (resumes: finished runs are skipped)");
    c->add_option("study", a->study, "study file (TOML)")->required();
    c->add_option("-j,--jobs", a->jobs, "runs at a time on this host (default: all cores)")
        ->check(CLI::Validator(
            [](std::string& v) -> std::string {
              long n = 0;
              try {
                n = std::stol(v);
              } catch (const std::exception&) {
                return "";  // not a number: the conversion reports it
              }
              return n >= 1 ? std::string()
                            : v + " is not allowed (allowed: a whole number >= 1 of runs at a time; leave "
                                  "--jobs out for all cores)";
            },
            "N >= 1"));
    c->add_flag("--dry-run", a->dry, "list every point with its run id and status; write nothing");
    c->add_option("--shard", a->shard,
                  "run only shard i of n (i/n, 0-based; default from SLURM_ARRAY_TASK_ID/COUNT)");
    c->add_flag("--force", a->force, "rerun every point, and replace a stored design that differs");
    std::string failed;
    for (const auto& name : statuses_of(StatusClass::failed)) failed += (failed.empty() ? "" : ", ") + name;
    c->add_flag("--rerun-failed", a->rerun_failed, "rerun failed runs (status class failed: " + failed + ")");
    c->add_option("--db", a->db, "database (default results/<study>/study.sqlite)");
    c->add_option("--reuse", a->reuse,
                  "before computing, copy the runs that this store holds with the same run id and the same "
                  "resolved scene (output settings included), ended ok or at a named stop (repeatable; "
                  "docs/sweep.md \"Reusing runs\")")
        ->allow_extra_args(false);
    c->add_flag("-q,--quiet", a->quiet, "no progress output");
    c->callback([a] {
      SweepOptions o;
      o.study_file = a->study;
      o.jobs = a->jobs >= 1 ? a->jobs : int(std::max(1u, std::thread::hardware_concurrency()));
      o.dry_run = a->dry;
      if (!a->shard.empty()) o.shard = parse_shard(a->shard, "--shard");
      o.force = a->force;
      o.rerun_failed = a->rerun_failed;
      o.quiet = a->quiet;
      o.db = a->db;
      o.reuse = a->reuse;
      for (const auto& in : o.reuse)  // before this sweep's own store is opened or made
        if (!std::filesystem::exists(in))
          throw InputError(SourceLoc{in, 0, 0}, "--reuse", in, "no such results store",
                           "a study's store written by hca sweep, e.g. results/<study>/study.sqlite");
      if (!o.reuse.empty() && (o.force || o.dry_run))
        throw InputError(SourceLoc{"--reuse", 0, 0}, "--reuse", o.reuse.front(),
                         o.force ? "--reuse with --force: --force computes every run again, so nothing would be reused"
                                 : "--reuse with --dry-run: a dry run reads only this study's store",
                         "--reuse without --force and --dry-run");
      const int rc = run_sweep(o);
      if (rc != 0) throw CLI::RuntimeError(rc);
    });
  }
  {
    auto study = std::make_shared<std::string>();
    auto db = std::make_shared<std::string>();
    auto* c = app.add_subcommand("status", "progress of a study (runs by status, design changed or not) or of a calibration (runs, budget, last chi2)");
    c->add_option("study", *study, "study or calibration file (TOML)")->required();
    c->add_option("--db", *db, "database (default results/<study>/study.sqlite)");
    c->callback([study, db] { show_status(*study, *db); });
  }
  {
    auto out = std::make_shared<std::string>();
    auto ins = std::make_shared<std::vector<std::string>>();
    auto force = std::make_shared<bool>(false);
    auto* c = app.add_subcommand("merge", "merge shard databases of one study into OUT");
    c->add_option("out", *out, "output database (created, or merged into)")->required();
    c->add_option("inputs", *ins, "shard databases")->required();
    c->add_flag("--force", *force, "merge stores whose study names differ (refused without it)");
    c->callback([out, ins, force] {
      merge_stores(*out, *ins, *force);
      std::cerr << "hca merge: wrote " << *out << "\n";
    });
  }
  {
    struct Args {
      std::string source, out, db, series;
    };
    auto a = std::make_shared<Args>();
    auto* c = app.add_subcommand("export", "write the results view (or one run's time series) as CSV");
    c->add_option("source", a->source, "study file (.toml) or database (or --db)");
    c->add_option("-o,--out", a->out, "CSV file (default: standard output)");
    c->add_option("--db", a->db, "database (default results/<study>/study.sqlite)");
    c->add_option("--series", a->series,
                  "RUN_ID: that run's time series instead (looked up in --db, the study's store, or results/*/)");
    c->callback([a] {
      if (!a->series.empty()) {
        export_series(a->series, a->source, a->db, a->out);
        return;
      }
      export_results(store_of(a->source, a->db), a->out);
    });
  }
  {
    auto src = std::make_shared<std::string>();
    auto db = std::make_shared<std::string>();
    auto* c = app.add_subcommand("runs", "list the runs of a study: point, run id, status, swept keys, strength");
    c->add_option("source", *src, "study file (.toml) or database (or --db)");
    c->add_option("--db", *db, "database (default results/<study>/study.sqlite)");
    c->callback([src, db] { list_runs(*src, *db); });
  }
  {
    auto target = std::make_shared<std::string>();
    auto src = std::make_shared<std::string>();
    auto db = std::make_shared<std::string>();
    auto* c = app.add_subcommand("show", "one run: resolved scene, outcomes, stage list and where its files are");
    c->add_option("run", *target, "run id (or a unique prefix), or a folder written by `hca run --out`")->required();
    c->add_option("source", *src, "study file (.toml) or database to look the run id up in");
    c->add_option("--db", *db, "database to look the run id up in (default: the study's, else results/*/*.sqlite)");
    c->callback([target, src, db] { show_run(*target, *src, *db); });
  }
}

}  // namespace hca::sweep
