#!/bin/bash
# A study as a Slurm job array: each array task runs one shard into its own database
# (results/<study>/shard-<i>-of-<n>.sqlite; i and n from SLURM_ARRAY_TASK_ID/_MIN/_COUNT), then
# one dependent job merges them:
#   jid=$(sbatch --parsable --array=0-7 scripts/sweep.sbatch studies/example-grid.toml)
#   sbatch --dependency=afterok:$jid --wrap \
#     "hca merge results/example-grid/study.sqlite results/example-grid/shard-*-of-8.sqlite"
# A shard re-submitted after a failure or a time-out resumes: finished runs are skipped. Resubmit
# one shard as `hca sweep STUDY.toml --shard i/n` (an array of one task would report n = 1).
#SBATCH --job-name=hca-sweep
#SBATCH --cpus-per-task=8
#SBATCH --time=04:00:00
#SBATCH --output=logs/%x-%A_%a.out
set -euo pipefail
study=${1:?usage: sbatch --array=0-N scripts/sweep.sbatch STUDY.toml}
mkdir -p logs
# One process per array task with a thread pool. For an MPI task farm instead, request
# --ntasks=N and run: srun hca sweep "$study" (rank 0 writes, the others compute).
exec hca sweep "$study" --jobs "${SLURM_CPUS_PER_TASK:-1}"
