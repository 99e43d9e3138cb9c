#!/usr/bin/env bash
# The main job: builds the project and runs the quick Fig. 1 study end to end.
#   1. hca sweep studies/fig1-quick.toml --jobs 2   (36 runs: 3 strain rates x 12 values of A_fluid)
#   2. hca fit  ... --law logistic                   (eq. 13 on the peak strength and on the first-failure
#                                                      stress against a_fluid_Pa; JSON + a row of the
#                                                      store's `fits` table each)
#   3. hca plot ...                                  (PNG + SVG of each, fitted law drawn)
# Output: results/fig1-quick/{study.sqlite, fit-logistic*.json, fig1-quick*.png|svg, results.csv}
# The store is made afresh (a store left by older code would only be resumed); HCA_RESUME=1 keeps it.
# HCA_BIN=path/to/hca uses that binary instead of building build/.
set -euo pipefail
cd "$(dirname "$0")/.."
if [[ -n "${HCA_BIN:-}" ]]; then HCA=$HCA_BIN; else bash scripts/build.sh; HCA=./build/app/hca; fi  # HCA_BIN: skip the build
STUDY=studies/fig1-quick.toml
OUT=results/fig1-quick
if [[ "${HCA_RESUME:-0}" != 1 ]]; then rm -rf "$OUT"; fi

t0=$(date +%s.%N)
$HCA sweep "$STUDY" --jobs 2
t1=$(date +%s.%N)
wall=$(/usr/bin/python3 -c "print(f'{$t1 - $t0:.0f}')")
echo "main job: study wall time ${wall} s (--jobs 2, $(nproc) cores)"
$HCA export "$STUDY" --out "$OUT/results.csv"

# eq. 13 on the peak strength (the paper's sigma_comp) and on the first-failure stress
$HCA fit "$STUDY" --law logistic --x a_fluid_Pa --y strength_Pa
$HCA fit "$STUDY" --law logistic --x a_fluid_Pa --y first_failure_stress_Pa

# reference levels: eq. 11 (undrained, from the engine's outcome sigma_min_eq11_Pa) and sigma_c (dry)
SMIN=$(/usr/bin/python3 -c "import csv,sys; print(next(csv.DictReader(open(sys.argv[1])))['sigma_min_eq11_Pa'])" "$OUT/results.csv")
SMIN_MPA=$(/usr/bin/python3 -c "print(f'{$SMIN / 1e6:.2f}')")
HLINES=(--hline "$SMIN=eq. 11: sigma_min = $SMIN_MPA MPa (undrained limit)" --hline "70e6=sigma_c = 70 MPa (the dry strength)")
XLABEL='$A_\mathrm{fluid} = \dot\varepsilon\,\eta\,\varphi_0 W^2/(4k)$ [Pa]   (engine outcome a_fluid_Pa)'
SERIES='$\dot\varepsilon$ [1/s]'
$HCA plot "$STUDY" --law logistic --fit "$OUT/fit-logistic.json" --series loading.strain_rate \
  --out "$OUT/fig1-quick" "${HLINES[@]}" --x-label "$XLABEL" --series-label "$SERIES" \
  --y-label '$\sigma_\mathrm{comp}$ = peak axial stress [Pa]' \
  --title 'Fig. 1a (quick): b = $\varphi_0$ = 0.1, W = 10 mm, W/d = 20; eq. 13 fitted to the peak strength'
$HCA plot "$STUDY" --law logistic --fit "$OUT/fit-logistic-first_failure_stress_Pa.json" \
  --y first_failure_stress_Pa --series loading.strain_rate \
  --out "$OUT/fig1-quick-first-failure" "${HLINES[@]}" --x-label "$XLABEL" --series-label "$SERIES" \
  --y-label 'stress at the first pair failure [Pa]' \
  --title 'Fig. 1a (quick): b = $\varphi_0$ = 0.1, W = 10 mm, W/d = 20; eq. 13 fitted to the first failure'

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
echo "main job done: the picture is results/fig1-quick/fig1-quick.png (.svg);"
echo "  first-failure stress: results/fig1-quick/fig1-quick-first-failure.png; data: results/fig1-quick/results.csv"
