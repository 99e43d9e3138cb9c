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
for d in o1 o2 o3 o4 o5 o6; do
  if [ -e "$tmp/$d" ]; then echo "FAIL: $d was written"; fail=1; fi
done
rm -rf "$tmp"
exit $fail
