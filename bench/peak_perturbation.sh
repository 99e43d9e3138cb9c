#!/usr/bin/env bash
# How well posed is a run's peak? The Fig. 1 sample (W/d = 40, A_fluid = 1e7 Pa, 25 1/s, physical
# inertia) for b = 0.1 and b = 1, run unperturbed, with the strain rate moved by +-1e-5 of itself
# (k held, so A_fluid moves by the same 1e-5), and with a pair-strength scatter of 1e-6 (three
# seeds). Prints the peak and the first failure of each run and their spread as a fraction of the
# panel's transition sigma_max - sigma_min (docs/benchmarks.md). About 30 s on 2 cores.
#   bash bench/peak_perturbation.sh [path/to/hca]
set -euo pipefail
cd "$(dirname "$0")/.."
HCA=${1:-build/app/hca}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
cases=("unperturbed|" "rate +1e-5|--set loading.strain_rate=25.00025"
       "rate -1e-5|--set loading.strain_rate=24.99975")
for seed in 1 2 3; do
  cases+=("scatter 1e-6, seed $seed|--set solid.strength_scatter=1e-6 --set scene.seed=$seed")
done
for b in 0.1 1; do
  n=0
  for c in "${cases[@]}"; do
    n=$((n + 1))
    # shellcheck disable=SC2086
    "$HCA" run -q scenes/uniaxial-wet.toml --set solid.pore_pressure_factor=$b \
      --set solid.permeability=6.25e-15 --set sample.element_size=0.00025 ${c#*|} \
      --out "$out/b$b-$n" > "$out/b$b-$n.log" 2>&1 &
    if (( n % 2 == 0 )); then wait; fi
  done
  wait
done
python3 - "$out" "${#cases[@]}" "${cases[@]}" <<'PY'
import json, sys
out, n, cases = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
transition = {"0.1": 7.7e6, "1": 37.6e6}  # sigma_max - sigma_min of each panel (error-front reference)
print(f"{'b':>4s}  {'case':24s} {'peak (MPa)':>11s} {'first failure (MPa)':>20s}")
for b in ("0.1", "1"):
    peaks, firsts = [], []
    for k in range(n):
        s = json.load(open(f"{out}/b{b}-{k + 1}/summary.json"))["outcomes"]
        peaks.append(s["strength_Pa"]); firsts.append(s["first_failure_stress_Pa"])
        print(f"{b:>4s}  {cases[k].split('|')[0]:24s} {peaks[-1] / 1e6:11.3f} {firsts[-1] / 1e6:20.4f}")
    t = transition[b]
    print(f"{b:>4s}  spread (max - min) / transition: peak {(max(peaks) - min(peaks)) / t:.2%}, "
          f"first failure {(max(firsts) - min(firsts)) / t:.3%}")
PY
