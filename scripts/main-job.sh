#!/usr/bin/env bash
# The main job: builds the project, runs the default scene end to end and draws its curve.
# Output: results/uniaxial-dry/{summary.json,series.csv,stress_strain.png}
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
./build/app/hca run scenes/uniaxial-dry.toml --out results/uniaxial-dry
/usr/bin/python3 scripts/plot_curve.py results/uniaxial-dry
echo "main job done: results/uniaxial-dry/stress_strain.png"
