#!/usr/bin/env bash
# The run-id check of an exact change: `hca sweep --dry-run` of every committed study whose store
# is committed (results/<name>/study.sqlite tracked by git) must find every run of its design in
# the store ("0 not in the store yet"): a change that moved a run id would show it as new.
#   bash bench/committed_run_ids.sh [HCA]
set -euo pipefail
cd "$(dirname "$0")/.."
HCA=${1:-build/app/hca}
fail=0 n=0
for db in $(git ls-files 'results/*/study.sqlite'); do
  name=$(basename "$(dirname "$db")")
  study=studies/$name.toml
  [ -f "$study" ] || study=bench/$name.toml
  [ -f "$study" ] || { echo "FAIL: $db: no studies/$name.toml or bench/$name.toml"; fail=1; continue; }
  last=$("$HCA" sweep "$study" --db "$db" --dry-run | tail -1)
  n=$((n + 1))
  case "$last" in
    *"; 0 not in the store yet") echo "ok: $name: $last" ;;
    *) echo "FAIL: $name: $last"; fail=1 ;;
  esac
done
[ $fail -eq 0 ] && echo "committed_run_ids: $n stores, no new run id" || exit 1
