#include "sweep/sweep_cli.hpp"

#include <thread>

#include "engine/params.hpp"
#include "sweep/runner.hpp"
#include "sweep/store.hpp"

namespace hca::sweep {

void add_cli(CLI::App& app) {
  {
    struct Args {
      std::string study, shard, db;
      int jobs = 0;
      bool dry = false, force = false, rerun_failed = false, quiet = false;
    };
    auto a = std::make_shared<Args>();
    auto* c = app.add_subcommand("sweep", "run every point of a study (resumes: finished runs are skipped)");
    c->add_option("study", a->study, "study file (TOML)")->required();
    c->add_option("-j,--jobs", a->jobs, "runs at a time on this host (default: all cores)");
    c->add_flag("--dry-run", a->dry, "list every point with its run id and status; write nothing");
    c->add_option("--shard", a->shard,
                  "run only shard i of n (i/n, 0-based; default from SLURM_ARRAY_TASK_ID/COUNT)");
    c->add_flag("--force", a->force, "rerun every point, and replace a stored design that differs");
    c->add_flag("--rerun-failed", a->rerun_failed, "rerun failed runs (timeout, unstable, error)");
    c->add_option("--db", a->db, "database (default results/<study>/study.sqlite)");
    c->add_flag("-q,--quiet", a->quiet, "no progress output");
    c->callback([a] {
      SweepOptions o;
      o.study_file = a->study;
      o.jobs = a->jobs > 0 ? a->jobs : int(std::max(1u, std::thread::hardware_concurrency()));
      o.dry_run = a->dry;
      if (!a->shard.empty()) o.shard = parse_shard(a->shard, "--shard");
      o.force = a->force;
      o.rerun_failed = a->rerun_failed;
      o.quiet = a->quiet;
      o.db = a->db;
      const int rc = run_sweep(o);
      if (rc != 0) throw CLI::RuntimeError(rc);
    });
  }
  {
    auto study = std::make_shared<std::string>();
    auto db = std::make_shared<std::string>();
    auto* c = app.add_subcommand("status", "progress of a study: runs by status, design changed or not");
    c->add_option("study", *study, "study file (TOML)")->required();
    c->add_option("--db", *db, "database (default results/<study>/study.sqlite)");
    c->callback([study, db] { show_status(*study, *db); });
  }
  {
    auto out = std::make_shared<std::string>();
    auto ins = std::make_shared<std::vector<std::string>>();
    auto* c = app.add_subcommand("merge", "merge shard databases of one study into OUT");
    c->add_option("out", *out, "output database (created, or merged into)")->required();
    c->add_option("inputs", *ins, "shard databases")->required();
    c->callback([out, ins] {
      merge_stores(*out, *ins);
      std::cerr << "hca merge: wrote " << *out << "\n";
    });
  }
  {
    auto src = std::make_shared<std::string>();
    auto out = std::make_shared<std::string>();
    auto* c = app.add_subcommand("export", "write the results view as CSV");
    c->add_option("source", *src, "study file (.toml) or database")->required();
    c->add_option("-o,--out", *out, "CSV file (default: standard output)");
    c->callback([src, out] { export_results(*src, *out); });
  }
}

}  // namespace hca::sweep
