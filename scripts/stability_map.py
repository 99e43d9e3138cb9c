#!/usr/bin/python3
"""Classify every run of stability-map studies (docs/stability.md) and draw the map.

Reads each study's store through `hca export` (the results view as CSV). Every run must fall in
exactly one class:

  ok          status ok, a finite positive strength at a positive strain, |energy_balance_error| <= ENERGY_BOUND and,
              in a fluid scene, |fluid_mass_balance_error| <= MASS_BOUND, no counted event
  stop:NAME   a named stop that is not a strength: max_strain, max_steps (the element-step cap),
              max_time
  fail:NAME   a named failure: status unstable, timeout or error, or a run that ended ok with a
              counted event (filtration_unconverged_steps, pressure_no_root_element_steps > 0)
  GARBAGE     status ok outside its balance bounds, or a non-finite (NaN) strength or balance:
              a finding, never acceptable
  UNFINISHED  pending or running: the study has not been run to its end
  UNKNOWN     any other status

Exit 0 when every run is ok, a stop or a failure; 1 when any run is GARBAGE, UNFINISHED or UNKNOWN
(with --check); 2 for bad input.

  /usr/bin/python3 scripts/stability_map.py [--hca BIN] [--db DB] [--check]
      [--csv-out DIR] [--figure DIR/NAME] [--table FILE.md] STUDY.toml [STUDY.toml ...]
"""
import argparse
import csv
import io
import math
import os
import subprocess
import sys
from collections import Counter, defaultdict

# Balance bounds (docs/stability.md, sec. 2): the worst |error| of the runs that ended ok, with a
# margin. Measured in the full map and the quick variant: energy <= 1.9e-3 (shear; uniaxial
# 4.7e-4), so 1e-2 (5x); fluid mass <= 5e-14 (round-off of the pairwise transfer), so 1e-12 (20x).
ENERGY_BOUND = 1e-2
MASS_BOUND = 1e-12

EVENT_COLUMNS = ("filtration_unconverged_steps", "pressure_no_root_element_steps")
# A status is read by its class (the store's status_class column, engine/protocol.hpp), never by
# its name: "not_fitted" ended at a limit (a stop), "failed" is a named failure.
STOP_CLASS, FAILED_CLASS = "not_fitted", "failed"


def number(row, key):
    """The column's value as a float; None when absent or empty; NaN kept as NaN."""
    v = row.get(key)
    if v is None or v == "":
        return None
    try:
        return float(v)
    except ValueError:
        return None


def classify(row):
    """(class, reason) of one results row."""
    status, cls = row.get("status", ""), row.get("status_class")
    if cls is None:
        sys.exit("the store predates the status_class column: run `hca sweep` on it once (it migrates)")
    if cls == STOP_CLASS:
        return "stop:" + status, row.get("message", "")
    if cls == FAILED_CLASS:
        return "fail:" + status, row.get("message", "")
    if status in ("pending", "running"):
        return "UNFINISHED", status
    if status != "ok":
        return "UNKNOWN", status
    strength = number(row, "strength_Pa")
    if strength is None or not math.isfinite(strength) or strength <= 0:
        return "GARBAGE", f"strength_Pa = {row.get('strength_Pa')!r}"
    # a peak at zero strain is no strength: the stress never rose under the loading (e.g. the
    # shear layer broke while it was pressed, before the shear began)
    peak_strain = number(row, "strain_at_peak")
    if peak_strain is None or not math.isfinite(peak_strain) or peak_strain <= 0:
        return "GARBAGE", (f"strain_at_peak = {row.get('strain_at_peak')!r}, strength "
                           f"{strength:.3g} Pa: the peak is not under the loading")
    for key in EVENT_COLUMNS:
        n = number(row, key)
        if n is not None and n > 0:
            return "fail:" + key, f"{key} = {n:g}"
    e = number(row, "energy_balance_error")
    if e is None or not math.isfinite(e):
        return "GARBAGE", f"energy_balance_error = {row.get('energy_balance_error')!r}"
    if abs(e) > ENERGY_BOUND:
        return "GARBAGE", f"|energy_balance_error| = {abs(e):.3g} > {ENERGY_BOUND}"
    fluid = row.get("fluid_mass_change_kg", "") != ""
    if fluid:
        m = number(row, "fluid_mass_balance_error")
        if m is None or not math.isfinite(m):
            return "GARBAGE", f"fluid_mass_balance_error = {row.get('fluid_mass_balance_error')!r}"
        if abs(m) > MASS_BOUND:
            return "GARBAGE", f"|fluid_mass_balance_error| = {abs(m):.3g} > {MASS_BOUND}"
    return "ok", ""


def export_rows(hca, study, db):
    cmd = [hca, "export", study] + (["--db", db] if db else [])
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.stderr.write(p.stderr)
        sys.exit(f"{' '.join(cmd)}: exit {p.returncode}")
    return p.stdout, list(csv.DictReader(io.StringIO(p.stdout)))


def scene_of(row, study):
    kind = row.get("scene.kind") or ("shear" if "shear" in os.path.basename(study) else "uniaxial")
    return kind


def region_table(rows):
    """Markdown table: class counts by scene, closure, rule and by ranges of each factor."""
    classes = sorted({r["class"] for r in rows})
    def line(label, sel):
        c = Counter(r["class"] for r in sel)
        return "| " + label + " | " + str(len(sel)) + " | " + " | ".join(
            str(c.get(k, 0)) for k in classes) + " |"
    out = ["| region | runs | " + " | ".join(classes) + " |",
           "|---|---|" + "---|" * len(classes)]
    out.append(line("all", rows))
    for key in ("scene", "scene.plane", "fluid.pore_volume_rule"):
        for v in sorted({r[key] for r in rows}):
            out.append(line(f"{key} = {v}", [r for r in rows if r[key] == v]))
    bins = [
        ("a_fluid", "A_fluid (Pa)", [(0, 1e4, "< 1e4 (past drained)"), (1e4, 1e8, "1e4 - 1e8"),
                                    (1e8, 1e11, "1e8 - 1e11"), (1e11, math.inf, "k = 0")]),
        ("loading.strain_rate", "rate (1/s)", [(0, 1, "0.1 - 1"), (1, 10, "1 - 10"),
                                              (10, math.inf, "10 - 100")]),
        ("w_over_d", "W/d", [(0, 16, "8 - 16"), (16, 40, "16 - 40"), (40, math.inf, "40 - 80")]),
        ("numerics.dt_safety", "dt_safety", [(0, 0.1, "0.02 - 0.1"), (0.1, 0.2, "0.1 - 0.2"),
                                             (0.2, 1, "0.2 - 0.2975")]),
        ("fluid.substep_safety", "substep_safety", [(0, 0.5, "0.02 - 0.5"), (0.5, 2, "0.5 - 1")]),
        ("solid.porosity", "phi0", [(0, 0.1, "0.02 - 0.1"), (0.1, 1, "0.1 - 0.4")]),
        ("b", "b", [(0, 0.5, "0 - 0.5"), (0.5, 2, "0.5 - 1")]),
    ]
    for key, name, ranges in bins:
        for lo, hi, label in ranges:
            sel = [r for r in rows if r.get(key) not in (None, "") and lo <= float(r[key]) < hi]
            if sel:
                out.append(line(f"{name} {label}", sel))
    return "\n".join(out) + "\n"


def draw(rows, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker
    colours = {"ok": "tab:green", "stop:max_steps": "tab:blue", "stop:max_strain": "tab:cyan",
               "stop:max_time": "tab:purple", "GARBAGE": "black"}
    def colour(c):
        return colours.get(c, "tab:red" if c.startswith("fail:") else "tab:gray")
    markers = {"uniaxial": "o", "shear": "s"}
    def a_plot(r):  # k = 0 drawn at 1e13 Pa
        a = float(r["a_fluid"])
        return 1e13 if a > 1e11 else a
    panels = [
        ("A_fluid, A' (Pa); k = 0 at 1e13", a_plot, "strain rate (1/s)",
         lambda r: float(r["loading.strain_rate"]), True, True),
        ("W/d (-)", lambda r: float(r["w_over_d"]), "numerics.dt_safety (-)",
         lambda r: float(r["numerics.dt_safety"]), True, False),
        ("porosity phi0 (-)", lambda r: float(r["solid.porosity"]),
         "K_fl a^2 / (phi0 K) (-)", lambda r: float(r["gain"]), False, True),
    ]
    combos = [(rule, plane) for rule in ("stress", "biot") for plane in ("stress", "strain")]
    fig, axes = plt.subplots(len(combos), 3, figsize=(15, 16), squeeze=False)
    order = sorted({r["class"] for r in rows},
                   key=lambda c: (c == "GARBAGE", c.startswith("fail:"), c == "ok", c))
    seen = {}
    for row_axes, (rule, plane) in zip(axes, combos):
        part = [r for r in rows
                if r["fluid.pore_volume_rule"] == rule and r["scene.plane"] == plane]
        for j, (ax, (xl, fx, yl, fy, xlog, ylog)) in enumerate(zip(row_axes, panels)):
            for z, c in enumerate(order):
                for scene, mk in markers.items():
                    sel = [r for r in part if r["class"] == c and r["scene"] == scene]
                    if not sel:
                        continue
                    h = ax.scatter([fx(r) for r in sel], [fy(r) for r in sel], c=colour(c),
                                   marker=mk, s=40 if c in ("ok",) or c.startswith("stop:") else 70,
                                   alpha=0.85, edgecolors="none", zorder=2 + z,
                                   label=f"{c} ({scene})")
                    seen.setdefault(f"{c} ({scene})", h)
            ax.set_xlabel(xl)
            ax.set_ylabel(yl)
            if xlog:
                ax.set_xscale("log")
            if ylog:
                ax.set_yscale("log")
            ax.grid(True, alpha=0.3)
            if j == 1:  # W/d: plain numbers on the log axis
                ax.set_xticks([8, 10, 20, 40, 80])
                ax.xaxis.set_major_formatter(matplotlib.ticker.ScalarFormatter())
                ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
            if j == 0:
                ax.set_title(f"pore-volume rule {rule}, plane {plane} ({len(part)} runs)",
                             loc="left", fontsize=10)
    fig.legend(list(seen.values()), list(seen.keys()), loc="lower center",
               ncol=min(4, len(seen)), fontsize=10, frameon=False)
    counts = Counter(r["class"] for r in rows)
    fig.suptitle(f"Stability map: {len(rows)} runs; class by colour, scene by marker "
                 f"(circle uniaxial, square shear)\n"
                 + ", ".join(f"{k} {v}" for k, v in sorted(counts.items())), fontsize=12)
    fig.tight_layout(rect=(0, 0.05, 1, 0.96))
    for ext in ("png", "svg"):
        fig.savefig(f"{path}.{ext}", dpi=110)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("studies", nargs="+")
    ap.add_argument("--hca", default=os.environ.get("HCA_BIN", "build/app/hca"))
    ap.add_argument("--db", action="append", default=[],
                    help="the store of each study, in order (default: the study's own)")
    ap.add_argument("--check", action="store_true",
                    help="exit 1 unless every run is ok, a named stop or a named failure")
    ap.add_argument("--csv-out", help="folder for each study's export (<study name>.csv)")
    ap.add_argument("--figure", help="path of the figure without extension (PNG and SVG)")
    ap.add_argument("--table", help="write the classes-by-region table (Markdown) here")
    args = ap.parse_args()
    if args.db and len(args.db) != len(args.studies):
        ap.error(f"--db given {len(args.db)} times for {len(args.studies)} studies: one per study")
    rows = []
    for i, study in enumerate(args.studies):
        text, part = export_rows(args.hca, study, args.db[i] if args.db else None)
        if args.csv_out:
            os.makedirs(args.csv_out, exist_ok=True)
            name = os.path.splitext(os.path.basename(study))[0]
            with open(os.path.join(args.csv_out, name + ".csv"), "w") as f:
                f.write(text)
        for r in part:
            r["study"] = study
            r["scene"] = scene_of(r, study)
            # b: the sample's (uniaxial) or the layer's (shear study)
            r["b"] = r.get("solid.pore_pressure_factor") or r.get("interface.pore_pressure_factor", "")
            r["class"], r["reason"] = classify(r)
            phi = float(r["solid.porosity"])
            kfl = float(r["fluid.bulk_modulus"]) if r.get("fluid.bulk_modulus") else float(r["k_fl"])
            a = float(r["biot_a"])
            r["gain"] = kfl * a * a / (phi * 12.5e9)  # K = solid.bulk_modulus default (not swept)
        rows += part
    counts = Counter(r["class"] for r in rows)
    print(f"{len(rows)} runs: " + ", ".join(f"{k} {v}" for k, v in sorted(counts.items())))
    for label, pick in (("class ok", lambda r: r["class"] == "ok"),
                        ("status ok (any class)", lambda r: r["status"] == "ok"),
                        ("every finished run", lambda r: r["status"] == "ok" or r["status_class"] == STOP_CLASS)):
        worst = defaultdict(float)
        for r in filter(pick, rows):
            for key in ("energy_balance_error", "fluid_mass_balance_error"):
                v = number(r, key)
                if v is not None and math.isfinite(v):
                    worst[key] = max(worst[key], abs(v))
        print(f"worst of {label}: " + ", ".join(f"|{k}| {v:.3g}" for k, v in sorted(worst.items())))
    bad = [r for r in rows if r["class"] in ("GARBAGE", "UNFINISHED", "UNKNOWN")]
    for r in rows:
        if r["class"] != "ok" and not r["class"].startswith("stop:"):
            print(f"  {r['class']:<28} {r['run_id']} {r['scene']:<8} plane={r['scene.plane']} "
                  f"rule={r['fluid.pore_volume_rule']} A={float(r['a_fluid']):.3g} "
                  f"rate={float(r['loading.strain_rate']):.3g} W/d={float(r['w_over_d']):.3g} "
                  f"dt={float(r['numerics.dt_safety']):.3g} sub={float(r['fluid.substep_safety']):.3g}"
                  f" phi0={float(r['solid.porosity']):.3g} gain={r['gain']:.3g}: {r['reason']}")
    table = region_table(rows)
    if args.table:
        with open(args.table, "w") as f:
            f.write(table)
    else:
        print(table)
    if args.figure:
        draw(rows, args.figure)
    if args.check and bad:
        print(f"{len(bad)} runs not classified as ok, a named stop or a named failure",
              file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
