#!/usr/bin/env bash
# Instructions per element-step of a scene's time step, by callgrind (deterministic: independent
# of the machine's load), for one or more hca binaries: the difference between runs of N1 and N2
# steps, so the set-up cancels.
#   bash bench/instructions.sh "SCENE --set k=v ..." BIN1 [BIN2 ...]
set -euo pipefail
args=$1; shift
N1=1000 N2=3000
for bin in "$@"; do
  tot=()
  for n in $N1 $N2; do
    out=$(mktemp)
    # shellcheck disable=SC2086
    valgrind --tool=callgrind --callgrind-out-file="$out" "$bin" run $args --set run.max_steps=$n \
      --set run.max_strain=1 --out "$(mktemp -d)" --quiet > /dev/null 2>&1 || true
    tot+=("$(callgrind_annotate "$out" 2>/dev/null | awk '/PROGRAM TOTALS/ {gsub(",", "", $1); print $1}')")
    rm -f "$out"
  done
  elements=$("$bin" run $args --set run.max_steps=1 --out "$(mktemp -d)" 2>&1 | sed -n 's/^hca: \([0-9]*\) elements.*/\1/p')
  echo "$bin: $(( (tot[1] - tot[0]) / (N2 - N1) )) instructions per step, $elements elements," \
       "$(( (tot[1] - tot[0]) / (N2 - N1) / elements )) per element-step"
done
