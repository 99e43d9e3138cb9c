#pragma once
// The sweep driver and the read-side commands: `hca sweep`, `hca status`, `hca export`.
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace hca::sweep {

struct Shard {
  int index = 0, count = 1;  // this shard runs the distinct runs whose shard_of() is index
};

// The shard of a run: its run id (hex) as a number, mod count. Independent of the design's order,
// so adding points to a study does not move a run to another shard.
int shard_of(const std::string& run_id, const Shard& shard);

// "i/n" with 0 <= i < n; throws InputError.
Shard parse_shard(const std::string& text, const std::string& origin);
// From SLURM_ARRAY_TASK_ID (minus SLURM_ARRAY_TASK_MIN) and SLURM_ARRAY_TASK_COUNT, if set.
std::optional<Shard> shard_from_env();

struct SweepOptions {
  std::string study_file;
  int jobs = 1;
  bool dry_run = false;
  std::optional<Shard> shard;
  bool force = false, rerun_failed = false, quiet = false;
  std::string db;  // "" = results/<study>/study.sqlite (shard: shard-<i>-of-<n>.sqlite)
  std::vector<std::string> reuse;  // stores to copy equal runs from before computing (reuse_runs)
};

// Returns the exit status (0; 1 when policy abort stopped the sweep). Bad input throws InputError.
int run_sweep(const SweepOptions& o);
int show_status(const std::string& study_file, const std::string& db);
int export_results(const std::string& study_or_db, const std::string& out);

std::string default_db(const std::string& study_name, const std::optional<Shard>& shard);

// "1 run", "2 runs", "0 runs": a count with its noun, singular for exactly one (`many` defaults to
// `one` + "s").
std::string count_of(std::size_t n, const std::string& one, const std::string& many = "");

}  // namespace hca::sweep
