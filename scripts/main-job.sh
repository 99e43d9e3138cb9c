#!/usr/bin/env bash
# The main job: builds the project and runs the quick Fig. 1 study end to end.
#   1. hca sweep studies/fig1a-quick.toml --jobs 2   (36 runs: 3 strain rates x 12 values of A_fluid)
#   2. hca fit  ... --law logistic                   (eq. 13 on the peak strength and on the first-failure
#                                                      stress against a_fluid_Pa; JSON + a row of the
#                                                      store's `fits` table each)
#   3. hca report studies/fig1a-quick.toml          (report.md: the figures, PNG + SVG, the fits with errors
#                                                      and the table against the paper, from the store alone)
# Output: results/fig1a-quick/{study.sqlite, fit-logistic*.json, results.csv, report.md, report.json,
#         fig1a-quick*.png|svg}
# The store is made afresh (a store left by older code would only be resumed); HCA_RESUME=1 keeps it.
# HCA_BIN=path/to/hca uses that binary instead of building build/.
set -euo pipefail
cd "$(dirname "$0")/.."
if [[ -n "${HCA_BIN:-}" ]]; then HCA=$HCA_BIN; else bash scripts/build.sh; HCA=./build/app/hca; fi  # HCA_BIN: skip the build
STUDY=studies/fig1a-quick.toml
OUT=results/fig1a-quick
if [[ "${HCA_RESUME:-0}" != 1 ]]; then rm -f "$OUT"/study.sqlite*; fi  # the store only: README.md stays

t0=$(date +%s.%N)
$HCA sweep "$STUDY" --jobs 2
t1=$(date +%s.%N)
wall=$(/usr/bin/python3 -c "print(f'{$t1 - $t0:.0f}')")
echo "main job: study wall time ${wall} s (--jobs 2, $(nproc) cores)"
$HCA export "$STUDY" --out "$OUT/results.csv"

# eq. 13 on the peak strength (the paper's sigma_comp) and on the first-failure stress
$HCA fit "$STUDY" --law logistic --x a_fluid_Pa --y strength_Pa
$HCA fit "$STUDY" --law logistic --x a_fluid_Pa --y first_failure_stress_Pa

/usr/bin/python3 - "$OUT" <<'PY'
import json, sys
out = sys.argv[1]
for name, what in (("fit-logistic", "peak strength"), ("fit-logistic-first_failure_stress_Pa", "first failure")):
    j = json.load(open(f"{out}/{name}.json"))
    p = j["parameters"]
    def pm(k, scale=1.0, unit=""):
        e = p[k]["stderr"]
        return f"{p[k]['value'] / scale:.4g} ± {e / scale:.2g}{unit}" if e is not None else f"{p[k]['value'] / scale:.4g} (undetermined){unit}"
    print(f"main job: eq. 13 on the {what}: p = {pm('p')}, sigma_min = {pm('sigma_min', 1e6, ' MPa')}, "
          f"sigma_max = {pm('sigma_max', 1e6, ' MPa')}, x0 = {pm('x0', 1e6, ' MPa')}; "
          f"R2 = {j['quality']['r2']:.4f}, n = {j['quality']['n_points']}, constrained: {j['constrained']}")
print("main job: paper: p ~ 1.8, sigma_min (eq. 11, b = 0.1) = 62.82 MPa, sigma_max ~ sigma_c = 70 MPa")
PY
# the report: figures (PNG + SVG), eq. 13 on both curves with errors, the table against the paper
$HCA report "$STUDY"
echo "main job done: the report is $OUT/report.md; the picture $OUT/fig1a-quick.png (.svg),"
echo "  the first-failure stress $OUT/fig1a-quick-first-failure.png; data: $OUT/results.csv"
