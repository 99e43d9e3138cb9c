#!/usr/bin/env python3
"""Figure of a calibration (`hca calibrate`): the measured table against the calibrated model.

usage: plot_calibration.py calibration.json OUT.png   -> OUT.png and OUT.svg

Top: the measured outcome (with its sigma) and the model at the optimum and at the start, against
A_fluid when the runs have it (else the first condition column), one colour per value of another
condition; eq. 13 fitted through the calibrated model when the report has it. Bottom: the
residuals (in sigma when the data have one). Headless: matplotlib's Agg backend.
"""
import json
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

UNIT_SCALE = {"Pa": (1e-6, "MPa")}


def nan(v):
    return float("nan") if v is None else float(v)


def label_of(key):
    names = {"a_fluid_Pa": "A_fluid (Pa)", "loading.strain_rate": "strain rate (1/s)",
             "solid.permeability": "permeability k (m²)"}
    return names.get(key, key)


def main(argv):
    if len(argv) != 3:
        sys.stderr.write(__doc__)
        return 2
    with open(argv[1]) as f:
        r = json.load(f)
    out = argv[2]
    rows = r["rows"]
    outcome = r["outcome"]
    unit = outcome.rsplit("_", 1)[-1] if "_" in outcome else ""
    scale, ulabel = UNIT_SCALE.get(unit, (1.0, unit))
    conds = r["conditions"]
    use_a = all(row["a_fluid_Pa"] is not None and row["a_fluid_Pa"] > 0 for row in rows)
    xkey = "a_fluid_Pa" if use_a else (conds[0] if conds else None)

    def xval(row):
        if xkey is None:
            return float(rows.index(row))
        if xkey == "a_fluid_Pa":
            return row["a_fluid_Pa"]
        return row["conditions"][xkey]

    skey = next((c for c in conds if c != xkey and len({row["conditions"][c] for row in rows}) > 1), None)
    if xkey == "a_fluid_Pa" and skey is None and "loading.strain_rate" in conds:
        skey = "loading.strain_rate"
    series = sorted({row["conditions"][skey] for row in rows}) if skey else [None]
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    xs = [xval(row) for row in rows]
    logx = all(x > 0 for x in xs) and max(xs) / min(xs) > 30

    fig, (ax, axr) = plt.subplots(2, 1, figsize=(10, 6.4), sharex=True,
                                  gridspec_kw={"height_ratios": [3, 1.2]})
    weighted = r["quality"]["weighted"]
    for k, sv in enumerate(series):
        sel = [row for row in rows if skey is None or row["conditions"][skey] == sv]
        c = colours[k % len(colours)]
        name = "" if skey is None else f"{label_of(skey)} = {sv:g}"
        x = [xval(row) for row in sel]
        y = [row["measured"] * scale for row in sel]
        e = [nan(row["sigma"]) * scale for row in sel] if weighted else None
        ax.errorbar(x, y, yerr=e, fmt="o", color=c, ms=6, capsize=3,
                    label=("measured" + (f", {name}" if name else "")))
        ax.plot(x, [nan(row["model"]) * scale for row in sel], "x", color=c, ms=9, mew=2,
                label=("calibrated model" + (f", {name}" if name else "")))
        ax.plot(x, [nan(row["model_at_start"]) * scale for row in sel], ".", color="0.55", ms=6,
                label=("model at the start" if k == 0 else None))
        res = [row["residual"] * (1.0 if weighted else scale) for row in sel]
        axr.plot(x, res, "o", color=c, ms=5)
    lg = r.get("logistic")
    if lg and xkey == "a_fluid_Pa":
        cx = lg["curve"]["x"]
        cy = [nan(v) * scale for v in lg["curve"]["y"]]
        p = {q["name"]: q for q in lg["parameters"]} if isinstance(lg["parameters"], list) else lg["parameters"]
        pv = p.get("p", {}).get("value")
        ax.plot(cx, cy, "-", color="0.3", lw=1.2,
                label="eq. 13 through the model" + (f" (p = {pv:.2f})" if pv is not None else ""))
    axr.axhline(0, color="0.5", lw=0.8)
    if logx:
        ax.set_xscale("log")
    names = {"strength_Pa": "strength", "first_failure_stress_Pa": "first failure stress"}
    oname = names.get(outcome, outcome)
    ax.set_ylabel(f"{oname} ({ulabel})" if ulabel else oname)
    axr.set_ylabel("residual (σ)" if weighted else f"residual ({ulabel})")
    axr.set_xlabel(label_of(xkey) if xkey else "row")
    title = [f"{r['name']}: {r['method']}, {r['runs']['distinct']} engine runs"
             + ("" if r.get("converged", True) else ", NOT converged")]
    for q in r["parameters"]:
        se = q["stderr"]
        u = q["unit"] if q["unit"] not in ("-", "") else ""
        if not q.get("identified", True):
            v = f"{q['value'] * 1e-6:.4g} MPa" if q["unit"] == "Pa" else f"{q['value']:.4g} {u}".rstrip()
            title.append(f"{q['key']} = {v} (at bound, not identified)")
        elif q["unit"] == "Pa":
            title.append(f"{q['key']} = {q['value'] * 1e-6:.4g} ± {nan(se) * 1e-6:.2g} MPa")
        else:
            title.append(f"{q['key']} = {q['value']:.4g} ± {nan(se):.2g} {u}".rstrip())
    ax.set_title("\n".join(title), fontsize=9)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0)
    ax.grid(True, alpha=0.3)
    axr.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=130)
    if out.endswith(".png"):
        fig.savefig(out[:-4] + ".svg")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
