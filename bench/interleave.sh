#!/usr/bin/env bash
# Before/after throughput of two engine_bench binaries, interleaved (A B A B ...) so that the
# machine's drift hits both alike: prints each benchmark's element-steps/s per round, the medians,
# their ratio B/A and the median of the per-round ratios (the robust figure: a round disturbed by
# the other core's load spoils one ratio, not the median).
#   bash bench/interleave.sh OLD/engine_bench NEW/engine_bench [ROUNDS] [FILTER]
set -euo pipefail
A=$1 B=$2 ROUNDS=${3:-5} FILTER=${4:-'BM_DryElasticBrittle/66|BM_WetCoupled/66'}
tmp=$(mktemp -d)
for r in $(seq 1 "$ROUNDS"); do
  for side in A B; do
    bin=${!side}
    "$bin" --benchmark_filter="$FILTER" --benchmark_min_time=${MIN_TIME:-1} --benchmark_format=json \
      > "$tmp/$side-$r.json" 2>/dev/null
  done
done
python3 - "$tmp" "$ROUNDS" <<'PY'
import json, statistics, sys
tmp, rounds = sys.argv[1], int(sys.argv[2])
rates = {}
for side in "AB":
    for r in range(1, rounds + 1):
        for b in json.load(open(f"{tmp}/{side}-{r}.json"))["benchmarks"]:
            rates.setdefault(b["name"], {"A": [], "B": []})[side].append(b["element_steps_per_s"])
print(f"{'benchmark':28s} {'median A':>10s} {'median B':>10s} {'B/A':>6s} {'med(B/A)':>8s}  rounds")
for name, v in rates.items():
    ma, mb = statistics.median(v["A"]), statistics.median(v["B"])
    ratios = [b / a for a, b in zip(v["A"], v["B"])]
    print(f"{name:28s} {ma:10.3e} {mb:10.3e} {mb / ma:6.3f} {statistics.median(ratios):8.3f}  per-round B/A: "
          + " ".join(f"{x:.3f}" for x in ratios))
PY
rm -rf "$tmp"
