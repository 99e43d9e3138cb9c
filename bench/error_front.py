#!/usr/bin/env python3
"""Run time against error for the Fig. 1 sample (bench/error-front.toml).

Reads the study's store through `hca export`, builds the reference of each (b, A_fluid) case by
Richardson extrapolation over W/d = 20, 40, 80 at 25 1/s (configurations 0, 1, 2), and writes
  docs/figures/error-front.png/.svg  error (fraction of the panel's sigma_max - sigma_min) vs wall
  bench/error-front-table.md         the table docs/benchmarks.md quotes
Usage: /usr/bin/python3 bench/error_front.py bench/error-front.toml [--hca build/app/hca]
"""
import argparse, csv, io, math, os, subprocess, sys

NAMES = {
    0: "W/d 20", 1: "W/d 40", 2: "W/d 80", 3: "W/d 10", 4: "W/d 28",
    5: "W/d 40, 12.5 1/s", 6: "W/d 40, 50 1/s", 7: "W/d 40, 100 1/s",
    8: "W/d 40, 2.5 1/s mass-scaled to 25", 9: "W/d 40, dt_safety 0.29",
    10: "W/d 40, damping 0.05", 11: "W/d 40, sub-step safety 0.1",
    12: "W/d 40, drained limit", 13: "W/d 20, 2.5 1/s scaled + drained limit",
    14: "W/d 28, 2.5 1/s scaled + drained limit",
}
QUANTITIES = [("first_failure_stress_Pa", "first failure"), ("strength_Pa", "peak")]


def load(study, hca):
    out = subprocess.run([hca, "export", study], check=True, capture_output=True, text=True).stdout
    rows = list(csv.DictReader(io.StringIO(out)))
    return [r for r in rows if r.get("status") == "ok"], rows


def richardson(f20, f40, f80):
    """Extrapolated value, observed order and an uncertainty (|f80 - f_inf|)."""
    d1, d2 = f20 - f40, f40 - f80
    if d1 != 0 and d2 != 0 and d1 / d2 > 1.0:
        p = math.log2(d1 / d2)
        finf = f80 - d2 / (2 ** p - 1)
        return finf, p, abs(f80 - finf)
    return f80, float("nan"), abs(f80 - f40)  # not in the asymptotic range: the finest, +- its step


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("study")
    ap.add_argument("--hca", default=os.path.join("build", "app", "hca"))
    a = ap.parse_args()
    ok, all_rows = load(a.study, a.hca)
    bad = [r for r in all_rows if r.get("status") != "ok"]
    runs = {}
    for r in ok:
        key = (float(r["solid.pore_pressure_factor"]), float(r["a_fluid"]), int(float(r["config"])))
        runs[key] = r
    bs = sorted({k[0] for k in runs})
    As = sorted({k[1] for k in runs})
    configs = sorted({k[2] for k in runs})
    ref, order = {}, {}
    for b in bs:
        for A in As:
            for q, _ in QUANTITIES:
                try:
                    f = [float(runs[(b, A, c)][q]) for c in (0, 1, 2)]
                except KeyError:
                    continue
                ref[(b, A, q)], order[(b, A, q)], _u = richardson(*f)
    lines = ["| configuration | b | wall (3 runs, s) | element-steps (3 runs) | worst first-failure error | worst peak error |",
             "|---|---|---|---|---|---|"]
    points = {}
    for b in bs:
        span = {q: ref[(b, As[0], q)] - ref[(b, As[-1], q)] for q, _ in QUANTITIES if (b, As[0], q) in ref}
        for c in configs:
            cases = [runs.get((b, A, c)) for A in As]
            if any(x is None for x in cases):
                continue
            wall = sum(float(x["wall_s"]) for x in cases)
            esteps = sum(float(x["element_steps_per_s"]) * float(x["wall_s"]) for x in cases)
            errs = {}
            for q, _ in QUANTITIES:
                errs[q] = max(abs(float(x[q]) - ref[(b, A, q)]) / span[q] for x, A in zip(cases, As))
            points[(b, c)] = (wall, esteps, errs)
            lines.append(f"| {c}: {NAMES.get(c, c)} | {b:g} | {wall:.1f} | {esteps:.3g} | "
                         f"{100 * errs[QUANTITIES[0][0]]:.2f}% | {100 * errs[QUANTITIES[1][0]]:.2f}% |")
    ref_lines = ["| b | A_fluid (Pa) | reference first failure (MPa) | order | reference peak (MPa) | order |",
                 "|---|---|---|---|---|---|"]
    for b in bs:
        for A in As:
            ff, pk = ref.get((b, A, QUANTITIES[0][0])), ref.get((b, A, QUANTITIES[1][0]))
            if ff is None:
                continue
            ref_lines.append(f"| {b:g} | {A:.0e} | {ff / 1e6:.3f} | {order[(b, A, QUANTITIES[0][0])]:.2f} | "
                             f"{pk / 1e6:.3f} | {order[(b, A, QUANTITIES[1][0])]:.2f} |")
    text = "\n".join(ref_lines) + "\n\n" + "\n".join(lines) + "\n"
    if bad:
        text += "\nRuns not ok: " + ", ".join(f"{r.get('config')}/{r.get('a_fluid')}/{r.get('status')}" for r in bad) + "\n"
    here = os.path.dirname(os.path.abspath(__file__))
    with open(os.path.join(here, "error-front-table.md"), "w") as f:
        f.write(text)
    print(text)

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.6), sharey=True)
    for ax, (q, qname) in zip(axes, QUANTITIES):
        for b, marker in zip(bs, "os"):
            pts = sorted((points[(b, c)][0], max(points[(b, c)][2][q], 1e-5), c) for c in configs if (b, c) in points)
            xs = [p[0] for p in pts]
            ys = [p[1] for p in pts]
            ax.scatter(xs, ys, marker=marker, label=f"b = {b:g}")
            for x, y, c in pts:
                ax.annotate(str(c), (x, y), textcoords="offset points", xytext=(4, 3), fontsize=7)
            front, best = [], float("inf")
            for x, y, c in pts:  # Pareto front: the cheapest point at each error level
                if y < best:
                    front.append((x, y))
                    best = y
            ax.step([p[0] for p in front], [p[1] for p in front], where="post", alpha=0.5)
        ax.axhline(0.02 if q.startswith("first") else 0.05, color="grey", ls="--", lw=0.8)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("wall time of the 3 runs (s, one core each)")
        ax.set_title(f"{qname}: worst error over A_fluid = 3e4, 1e7, 1e9 Pa")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("|error| / (sigma_max - sigma_min)")
    axes[0].legend()
    fig.text(0.5, 0.005, "numbers: configurations (bench/error_front.py); dashed: the budget "
             "(2% first failure, 5% peak); errors below 1e-5 drawn at 1e-5", ha="center", fontsize=8)
    fig.tight_layout(rect=(0, 0.03, 1, 1))
    figdir = os.path.join(here, "..", "docs", "figures")
    os.makedirs(figdir, exist_ok=True)
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(figdir, f"error-front.{ext}"), dpi=130)


if __name__ == "__main__":
    sys.exit(main())
