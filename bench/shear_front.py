#!/usr/bin/env python3
"""The shear front's table from the store of bench/shear-front.toml (read through `hca export`).

  /usr/bin/python3 bench/shear_front.py bench/shear-front.toml [--hca build/app/hca] [--out FILE.md]
      [--plot docs/figures/shear-quasi-static.png] [--cost bench/fig5a-cost.toml]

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
* the quasi-static limit (docs/model.md): over the rate ladder 12.5, 25, 50, 100, 200 1/s at 96
  row spacings (configurations 3, 6, 0, 7, 4), each quantity's change from its 12.5 1/s value, and
  per case the largest rate, with its inertia number eps_dot L E / (c_P sigma_c), at which both
  quantities stay within 0.5 % (LIMIT; starred where a slower rate is over, i.e. tau_c scatters
  between rates by as much); the limit of the shear scene is read at k = 0 and A' = 2 MPa.
With --cost: one Fig. 5a curve (18 runs, bench/fig5a-cost.toml) at 96 and at 48 row spacings, its
wall time (sum of wall_s), the ratio, and the largest difference of the two curves' tau_c and first
failure as a fraction of the curve's own amplitude |tau_c(k = 0) - tau_c(A' = 1 MPa)|.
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
RATE_LADDER = [(3, 12.5), (6, 25.0), (0, 50.0), (7, 100.0), (4, 200.0)]  # (configuration, 1/s)
LIMIT = 0.005
# inertia number per 1/s of the sample: L E / (c_P sigma_c) = 0.01 m x 15 GPa / (2900.6 m/s x 70 MPa)
INERTIA_PER_RATE = 0.01 * 15e9 / (2900.596755576607 * 70e6)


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
    ap.add_argument("--plot")
    ap.add_argument("--cost")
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
    out += rate_ladder(runs)
    if a.cost:
        out += curve_cost(a.hca, a.cost)
    text = "\n".join(out) + "\n"
    if a.plot:
        plot(runs, a.plot)
    if a.out:
        open(a.out, "w").write(text)
    print(text)


def curve_cost(hca, study):
    p = subprocess.run([hca, "export", study], capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(p.stderr)
    curves = defaultdict(dict)  # spacings -> key -> row
    for r in csv.DictReader(io.StringIO(p.stdout)):
        key = "k0" if float(r["undrained"]) == 1 else float(r["a_shear"])
        curves[int(float(r["spacings"]))][key] = r
    out = ["### One Fig. 5a curve: cost at today's and at the chosen setting (h = 2 GPa, 50 1/s)\n",
           "| row spacings | runs | statuses not ok | wall (s, summed) |", "|---|---|---|---|"]
    wall = {}
    for sp in sorted(curves, reverse=True):
        rows = curves[sp].values()
        done = [r for r in rows if r.get("wall_s", "") != ""]
        wall[sp] = sum(float(r["wall_s"]) for r in done)
        bad = [r["status"] for r in rows if r.get("status") != "ok"]
        out.append(f"| {sp} | {len(done)} of {len(rows)} | {', '.join(bad) or 'none'} | {wall[sp]:.0f} |")
    if 96 in wall and 48 in wall and wall[96] > 0:
        out.append(f"\nCost ratio 48 / 96 row spacings: {wall[48] / wall[96]:.3f}.")
        ref = curves[96]
        amp = None
        if value(ref.get("k0"), "strength_Pa") and value(ref.get(1e6), "strength_Pa"):
            amp = abs(value(ref["k0"], "strength_Pa") - value(ref[1e6], "strength_Pa"))
        for q, qn in QUANTITIES:
            diffs = [abs(value(curves[48][k], q) - value(ref[k], q)) for k in ref
                     if k in curves[48] and value(ref[k], q) is not None and value(curves[48][k], q) is not None]
            if diffs and amp:
                out.append(f"Largest |48 - 96| of {qn} over the curve: {max(diffs) / 1e6:.3f} MPa, "
                           f"{100 * max(diffs) / amp:.1f} % of the 96-spacing amplitude {amp / 1e6:.2f} MPa.")
    out.append("")
    return out


def ladder_changes(runs, h, case):
    """{rate: (d tau_c, d first failure)} relative to 12.5 1/s (None where a run is missing)."""
    base = runs[(h, case)].get(3)
    out = {}
    for c, rate in RATE_LADDER:
        r = runs[(h, case)].get(c)
        vals = [value(r, q) for q, _ in QUANTITIES]
        refs = [value(base, q) for q, _ in QUANTITIES]
        out[rate] = None if None in vals or None in refs else tuple(v / b - 1 for v, b in zip(vals, refs))
    return out


def rate_ladder(runs):
    out = ["### The quasi-static limit (rate ladder at 96 row spacings)\n",
           "Change from 12.5 1/s, tau_c / first failure (%); inertia number eps_dot L E / (c_P sigma_c) "
           f"= {INERTIA_PER_RATE:.4g} s x eps_dot. LIMIT: the largest rate at which both stay within "
           f"{100 * LIMIT:g} % (* a slower rate of the ladder is over: the scatter of tau_c between "
           "rates, not inertia).\n",
           "| h | case | " + " | ".join(f"{r:g} 1/s (I = {r * INERTIA_PER_RATE:.3f})" for _, r in RATE_LADDER[1:])
           + " | LIMIT |", "|---|---|" + "---|" * (len(RATE_LADDER) - 1) + "---|"]
    for h in sorted({h for h, _ in runs}, reverse=True):
        for case, label in CASES:
            ch = ladder_changes(runs, h, case)
            cells, passing, failing = [], [], []
            for _, rate in RATE_LADDER[1:]:
                d = ch[rate]
                if d is None:
                    cells.append("n/a")
                    continue
                cells.append(f"{100 * d[0]:+.2f} / {100 * d[1]:+.2f}")
                (passing if max(abs(d[0]), abs(d[1])) <= LIMIT else failing).append(rate)
            if not passing:
                lim = "none above 12.5 1/s"
            else:
                limit = max(passing)
                lim = f"{limit:g} 1/s (I = {limit * INERTIA_PER_RATE:.3f})"
                slower = [r for r in failing if r < limit]
                if slower:  # a slower rate off by more: the quantity's scatter between rates
                    lim += " *" + ", ".join(f"{r:g}" for r in slower) + " 1/s over"
            out.append(f"| {h / 1e9:g} GPa | {label} | " + " | ".join(cells) + f" | {lim} |")
    out.append("")
    return out


def plot(runs, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    hs = sorted({h for h, _ in runs}, reverse=True)
    fig, axes = plt.subplots(1, len(hs), figsize=(5.2 * len(hs), 4.4), squeeze=False)
    for ax, h in zip(axes[0], hs):
        for (case, label), color in zip(CASES, ["C0", "C1", "C2", "C3"]):
            ch = ladder_changes(runs, h, case)
            rates = [r for _, r in RATE_LADDER if ch[r] is not None]
            for k, (style, qname) in enumerate([("-o", "tau_c"), (":s", "first failure")]):
                ax.plot([r * INERTIA_PER_RATE for r in rates], [100 * ch[r][k] for r in rates], style,
                        color=color, label=f"{label}, {qname}", ms=4)
        ax.axhspan(-100 * LIMIT, 100 * LIMIT, color="0.9", zorder=0)
        ax.axvline(50 * INERTIA_PER_RATE, color="0.5", lw=0.8, ls="--")
        ax.set_xscale("log")
        ax.set_xlabel("inertia number eps_dot L E / (c_P sigma_c)")
        ax.set_ylabel("change from 12.5 1/s (%)")
        ax.set_title(f"h = {h / 1e9:g} GPa, 96 row spacings (grey: +-0.5 %; dashed: 50 1/s)", fontsize=9)
        ax.grid(alpha=0.3)
    axes[0][0].legend(fontsize=6.5, loc="upper left", ncol=2)
    fig.suptitle("The shear scene's quasi-static limit: tau_c and first failure against rate "
                 "(bench/shear-front.toml)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=130)


if __name__ == "__main__":
    main()
