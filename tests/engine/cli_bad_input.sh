#!/usr/bin/env bash
# The hca CLI refuses bad input with a message naming the problem and exit code 2, and writes
# nothing. Usage: cli_bad_input.sh HCA DATA_DIR
set -u
HCA=$1; DATA=$2; fail=0; tmp=$(mktemp -d)
expect() {  # expect CODE PATTERN -- args...
  local code=$1 pat=$2; shift 3
  out=$("$HCA" "$@" 2>&1); rc=$?
  if [ "$rc" != "$code" ] || ! grep -qF -- "$pat" <<<"$out"; then
    echo "FAIL: hca $* -> rc=$rc, output: $out (wanted rc=$code and '$pat')"; fail=1
  else echo "ok: hca $* -> $pat"; fi
}
expect 2 "scene file not found" -- run "$tmp/missing.toml" --out "$tmp/o1"
expect 2 "unknown key" -- run "$DATA/unknown_key.toml" --out "$tmp/o2"
expect 2 "bad_rate.toml:2:" -- run "$DATA/bad_rate.toml" --out "$tmp/o3"
expect 2 "Poisson" -- run "$DATA/bad_moduli.toml" --out "$tmp/o4"
expect 2 "W/d" -- run "$DATA/coarse.toml" --out "$tmp/o5"
expect 2 "expected a number" -- run "$DATA/coarse.toml" --set sample.element_size=big --out "$tmp/o6"
# silent wrong results of the past, now refused (the reliability issue's list)
SCN=$(dirname "$DATA")/../../scenes
: > "$tmp/empty.toml"
expect 2 "is a directory" -- run "$tmp" --out "$tmp/o7"
expect 2 "is a directory" -- run / --out "$tmp/o7"
expect 2 "not a regular file" -- run /dev/null --out "$tmp/o7"
expect 2 "cannot be opened: File name too long" -- run "$tmp/$(printf 'x%.0s' $(seq 1 300)).toml" --out "$tmp/o7"
expect 2 "the scene is empty" -- run "$tmp/empty.toml" --out "$tmp/o7"
expect 2 "this scene is dry" -- run "$SCN/uniaxial-dry.toml" --set solid.permeability=1e-15 --out "$tmp/o7"
expect 2 "stable bound" -- run "$SCN/uniaxial-dry.toml" --set numerics.dt_safety=0.35 --out "$tmp/o7"
expect 2 "stable bound" -- run "$SCN/uniaxial-dry.toml" --set numerics.damping_ratio=1 --out "$tmp/o7"
expect 2 "sub-steps per mechanical step" -- run "$SCN/uniaxial-wet.toml" --set sample.element_size=0.001 \
  --set solid.permeability=1e-3 --set fluid.filtration=explicit --out "$tmp/o7"
expect 2 "sub-steps per mechanical step" -- run "$SCN/uniaxial-wet.toml" --set sample.element_size=0.001 \
  --set fluid.substep_safety=1e-12 --set fluid.filtration=explicit --out "$tmp/o7"
expect 2 "empty output directory" -- run "$SCN/uniaxial-dry.toml" --out ""
expect 2 "solid.permeability" -- run "$SCN/uniaxial-wet.toml" --set solid.permeability=1e20 --out "$tmp/o7"
# a large permeability is taken by the implicit scheme and gives the drained (dry) strength
out=$("$HCA" run "$SCN/uniaxial-wet.toml" --set sample.element_size=0.001 --set solid.permeability=1e-3 \
      --out "$tmp/k" 2>&1)
if grep -q "filtration(implicit)" <<<"$out" && grep -q "strength 70.0" <<<"$out" &&
   grep -q '"filtration_unconverged_steps": 0' "$tmp/k/summary.json"; then
  echo "ok: k = 1e-3 m^2 runs implicit, converged, drained strength"
else echo "FAIL: k = 1e-3 m^2: $out"; fail=1; fi
for d in o1 o2 o3 o4 o5 o6 o7; do
  if [ -e "$tmp/$d" ]; then echo "FAIL: $d was written"; fail=1; fi
done
rm -rf "$tmp"
exit $fail
