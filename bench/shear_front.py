#!/usr/bin/env python3
"""The shear front's table from the store of bench/shear-front.toml (read through `hca export`).

  /usr/bin/python3 bench/shear_front.py bench/shear-front.toml [--hca build/app/hca] [--out FILE.md]

Per hardening h and case (A' = 2e5, 200, 2 MPa, k = 0) and for both quantities (tau_c =
strength_Pa, the first failure): the value of every configuration, its run time, and
* the resolution ladder 48, 96, 192 row spacings (configurations 1, 0, 2) at 50 1/s: the successive
  differences d1 = |q96 - q48| and d2 = |q192 - q96|; "converged" when d2 <= d1 / 2 (the
  differences shrink by at least 2x per doubling), else "not converged" with the ladder;
* the error of each configuration against the finest setting (192 row spacings, 50 1/s), as a
  fraction of the Fig. 5a amplitude |tau_c(k = 0) - tau_c(A' = 2 MPa)| at that setting and h;
  only for converged quantities (a quantity that is not converged carries no error budget);
* the chosen setting: the cheapest configuration (run time summed over the four cases) whose
  converged quantities are all within 2 % of the amplitude.
Runs that did not end `ok` are shown with their status and take no part in the errors.
"""
import argparse
import csv
import io
import subprocess
import sys
from collections import defaultdict

CONFIGS = {0: "96 spacings, 50 1/s (default)", 1: "48 spacings, 50 1/s", 2: "192 spacings, 50 1/s",
           3: "96 spacings, 12.5 1/s", 4: "96 spacings, 200 1/s", 5: "96 spacings, 12.5 1/s mass-scaled to 50",
           6: "96 spacings, 25 1/s", 7: "96 spacings, 100 1/s"}
CASES = [("2e11", "A' = 2e5 MPa"), ("2e8", "A' = 200 MPa"), ("2e6", "A' = 2 MPa"), ("k0", "k = 0")]
QUANTITIES = [("strength_Pa", "tau_c"), ("first_failure_stress_Pa", "first failure")]
BUDGET = 0.02


def load(hca, study):
    p = subprocess.run([hca, "export", study], capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(p.stderr)
    rows = list(csv.DictReader(io.StringIO(p.stdout)))
    runs = defaultdict(dict)  # (h, case) -> config -> row
    for r in rows:
        h = float(r["interface.hardening_modulus"])
        a = float(r["a_shear"])
        case = "k0" if float(r["undrained"]) == 1 else {2e11: "2e11", 2e8: "2e8", 2e6: "2e6"}.get(a, str(a))
        runs[(h, case)][int(float(r["config"]))] = r
    return runs


def value(r, q):
    if r is None or r.get("status") != "ok" or r.get(q, "") == "":
        return None
    return float(r[q])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("study")
    ap.add_argument("--hca", default="build/app/hca")
    ap.add_argument("--out")
    a = ap.parse_args()
    runs = load(a.hca, a.study)
    out = []
    for h in sorted({h for h, _ in runs}, reverse=True):
        ref = lambda case, q: value(runs[(h, case)].get(2), q)  # noqa: E731
        amp = None
        if ref("k0", "strength_Pa") is not None and ref("2e6", "strength_Pa") is not None:
            amp = abs(ref("k0", "strength_Pa") - ref("2e6", "strength_Pa"))
        out.append(f"### h = {h / 1e9:g} GPa\n")
        out.append("Fig. 5a amplitude |tau_c(k = 0) - tau_c(A' = 2 MPa)| at 192 spacings, 50 1/s: "
                   + (f"{amp / 1e6:.3f} MPa\n" if amp else "not available (a reference run is missing or not ok)\n"))
        converged = {}
        out.append("| case | quantity | 48 | 96 | 192 | d1 | d2 | ladder |\n|---|---|---|---|---|---|---|---|")
        for case, label in CASES:
            for q, qn in QUANTITIES:
                v = [value(runs[(h, case)].get(c), q) for c in (1, 0, 2)]
                if None in v:
                    shown = " | ".join(f"{x / 1e6:.3f}" if x is not None else
                                       (runs[(h, case)].get(c) or {}).get("status", "not run") for x, c in zip(v, (1, 0, 2)))
                    out.append(f"| {label} | {qn} | {shown} | | | incomplete |")
                    continue
                d1, d2 = abs(v[1] - v[0]), abs(v[2] - v[1])
                ok = d2 <= 0.5 * d1
                converged[(case, q)] = ok
                out.append(f"| {label} | {qn} | {v[0] / 1e6:.3f} | {v[1] / 1e6:.3f} | {v[2] / 1e6:.3f} | "
                           f"{d1 / 1e6:.3f} | {d2 / 1e6:.3f} | {'converged' if ok else 'NOT converged'} |")
        out.append("")
        out.append("| configuration | run time (s, 4 cases) | worst error of converged quantities (% of amplitude) | statuses |")
        out.append("|---|---|---|---|")
        best, all_complete = None, True
        for c, name in CONFIGS.items():
            wall, worst, statuses, complete = 0.0, 0.0, [], True
            for case, _ in CASES:
                r = runs[(h, case)].get(c)
                if r is None or r.get("wall_s", "") == "":  # not in the store, pending or running
                    complete = False
                    statuses.append(r["status"] if r else "not run")
                    continue
                wall += float(r["wall_s"])
                statuses.append(r["status"])
                for q, _ in QUANTITIES:
                    v, rv = value(r, q), ref(case, q)
                    if not converged.get((case, q)):
                        continue
                    if v is None or rv is None or not amp:
                        complete = False
                        continue
                    worst = max(worst, abs(v - rv) / amp)
            all_complete &= complete
            err = f"{100 * worst:.2f}" if complete else "incomplete"
            out.append(f"| {c}: {name} | {wall:.0f} | {err} | {', '.join(statuses)} |")
            if complete and c != 2 and worst <= BUDGET and (best is None or wall < best[1]):
                best = (c, wall)
        out.append("")
        out.append(f"Chosen setting at h = {h / 1e9:g} GPa: "
                   + (f"configuration {best[0]} ({CONFIGS[best[0]]}), {best[1]:.0f} s for the four cases.\n" if best
                      else "none: no configuration but the reference is within 2 % of the amplitude.\n" if all_complete
                      else "none yet (no complete configuration within 2 % of the amplitude).\n"))
    text = "\n".join(out) + "\n"
    if a.out:
        open(a.out, "w").write(text)
    print(text)


if __name__ == "__main__":
    main()
