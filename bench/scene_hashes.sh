#!/usr/bin/env bash
# The bitwise check of an exact change (a refactor, a kernel speed-up): runs ten small scenes that
# together take every stage of the engine and both scene kinds, and compares, per scene, the SHA-256
# of its series.csv and of summary.json's run id and outcomes (timing fields `wall_s` and
# `element_steps_per_s` left out) with the table below, which was taken on main before the change.
#   bash bench/scene_hashes.sh [HCA]          check (exit 1 on any difference)
#   bash bench/scene_hashes.sh [HCA] --print  print the table (to replace the one below, only
#                                             for a change that is meant to move results)
# The scenes are the committed scenes/*.toml at a coarse resolution (W/d = 20, the shear sample at
# 48 row spacings) so that the whole check takes about a minute on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
HCA=${1:-build/app/hca}
MODE=${2:-check}
[ "${1:-}" = "--print" ] && { HCA=build/app/hca; MODE=--print; }

# name | scene file | overrides (key=value, space separated)
SCENES=(
  "dry|scenes/uniaxial-dry.toml|sample.element_size=0.0005"
  "dry-local-damping|scenes/uniaxial-dry.toml|sample.element_size=0.0005 numerics.damping=local numerics.damping_ratio=0.05"
  "undrained|scenes/uniaxial-wet.toml|sample.element_size=0.0005 solid.permeability=0"
  "coupled|scenes/uniaxial-wet.toml|sample.element_size=0.0005"
  "b1|scenes/uniaxial-wet.toml|sample.element_size=0.0005 solid.pore_pressure_factor=1 solid.permeability=1e-13"
  "plastic-plane-strain|scenes/uniaxial-wet.toml|sample.element_size=0.0005 scene.plane=strain solid.plasticity=true"
  "implicit-drained-end|scenes/uniaxial-wet.toml|sample.element_size=0.0005 solid.permeability=1e-11 fluid.filtration=implicit"
  "periodic|scenes/uniaxial-dry.toml|sample.element_size=0.0005 sample.periodic_x=true"
  "shear-undrained|scenes/shear-undrained.toml|sample.element_size=0.0002406 run.max_strain=0.015"
  "shear-coupled|scenes/shear-undrained.toml|sample.element_size=0.0002406 solid.permeability=1e-13 interface.permeability=1e-13 fluid.boundary_top=held fluid.boundary_bottom=held run.max_strain=0.015"
)

# name series-sha256 outcomes-sha256 (taken on main at 9818376, hca-model-2; the run id hashes the model version too)
EXPECTED='
dry a9159b98b02a184b65f200e37a1fb5da6da85639017a0b28bb6d5d91b514b1e3 8278e0b67a532ad1443ef6d66ba109328a265e0d052908bd26beb90a5685d73e
dry-local-damping 22051fac6331d50af4202f1a65bdbc5bedb8a638243d972ee0ba58b1521bd776 5fec66a82fad9b726c41b5f8cdce366c6a03dd37a953eca14a1d491a9bff4614
undrained a90a53845a2eac2200bc36132d81c5a6bf20cb969218efa9e6edf869f411cbef b04121f6facdb00c6dc333865b757019221833c3b3816ce4597494e61dd6b108
coupled 3ff3261ce9c8c6dfc7bf1f68db400f0847d1004624776fb33e76126ea6c28b04 74e9232fe39667fc8f69f18cf4b6979389174982fc840b80d1fb0df1b9d30a30
b1 60ee685156d364bd25480ada82293508c32e8003b392a466b856c96442428ca4 fbf9dfc93f94ae4a197c794eb2c9b66a4eb22da19a7fecc8213e2aaf9c87c929
plastic-plane-strain d91636ee21f531ef63cb57495f42f539e1798601d6d6e3f84b6ec29011458e4e cd4136f3f3d6e9446372d0e8b8d7048c5bccee2020205c0cdbf50dcf4844c4d1
implicit-drained-end 85fc236780b07445366f15c283d01051b9a861b592e3a8768534228e7bc9d7ed d80ef5df1e14582e1f4e4ecb5af23fbe3694f77bcfb19dc9cc66afb0b4279445
periodic aa3225e0aef2dbcded5962f17fe01c9a892735df517a34e449818fe92b781ed8 5b5d7f79d64f768a044d51747506613e747939bd0e8f59770e78eabb1f67e869
shear-undrained 5a552aeb13a1068ea2eb4f5c5766596a178a4e866dfa043ddf6928597b5fc667 e40063f11a038277dfbf8c00b1bd3ca1cd52682217228276d003f58c03c8065b
shear-coupled 5a5104539c4b05c913927a66760db3192075e51699f7df59d9e7558bee0c5d01 e752404f6e1263c181d6cd099c3f3324932f579271f0c297864fdcd0215c16a8
'

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
table=""
fail=0
for entry in "${SCENES[@]}"; do
  IFS='|' read -r name scene overrides <<<"$entry"
  sets=()
  for kv in $overrides; do sets+=(--set "$kv"); done
  out="$tmp/$name"
  if ! "$HCA" run "$scene" "${sets[@]}" --out "$out" -q >"$tmp/$name.log" 2>&1; then
    echo "FAIL: $name: hca run exited non-zero"; cat "$tmp/$name.log"; fail=1; continue
  fi
  series=$(sha256sum "$out/series.csv" | cut -d' ' -f1)
  outcomes=$(python3 -c '
import json, sys
j = json.load(open(sys.argv[1]))
o = {k: v for k, v in j["outcomes"].items() if k not in ("wall_s", "element_steps_per_s")}
print(json.dumps({"run_id": j["run_id"], "outcomes": o}, sort_keys=True))' "$out/summary.json" | sha256sum | cut -d' ' -f1)
  line="$name $series $outcomes"
  table+="$line"$'\n'
  if [ "$MODE" != "--print" ]; then
    want=$(printf '%s\n' "$EXPECTED" | awk -v n="$name" '$1 == n')
    if [ -z "$want" ]; then echo "FAIL: $name: no expected hashes in the table"; fail=1
    elif [ "$want" != "$line" ]; then
      echo "FAIL: $name differs"; echo "   expected $want"; echo "   got      $line"; fail=1
    else echo "ok: $name"; fi
  fi
done
if [ "$MODE" = "--print" ]; then printf '%s' "$table"; exit 0; fi
[ $fail -eq 0 ] && echo "scene_hashes: all ${#SCENES[@]} scenes bitwise the same" || exit 1
