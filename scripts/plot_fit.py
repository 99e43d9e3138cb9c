#!/usr/bin/env python3
"""Render a fit plot from the JSON spec written by `hca plot` (fit/plot.cpp).

usage: plot_fit.py SPEC.json PREFIX   -> PREFIX.png, PREFIX.svg

The spec holds the data points (optionally with a series value each), the fitted curve on a grid,
residuals, axis labels with units, whether x is logarithmic, legend lines with the parameters and,
optionally, reference levels ("hlines": [{"y", "label"}], drawn dashed).
Headless: matplotlib's Agg backend.
"""
import json
import math
import sys

import matplotlib

matplotlib.use("Agg")
# the same figure gives the same SVG (no date, fixed element ids), so a redrawn figure diffs only where it changed
matplotlib.rcParams["svg.hashsalt"] = "hca"
import matplotlib.pyplot as plt  # noqa: E402


def fmt_series(v):
    if v is None:
        return "n/a"
    if v != 0 and (abs(v) >= 1e4 or abs(v) < 1e-2):
        return f"{v:.3g}"
    return f"{v:g}"


def main(argv):
    if len(argv) != 3:
        sys.stderr.write(__doc__)
        return 2
    with open(argv[1]) as f:
        spec = json.load(f)
    prefix = argv[2]
    pts = spec["points"]
    x = [float("nan") if v is None else v for v in pts["x"]]
    y = [float("nan") if v is None else v for v in pts["y"]]
    res = [float("nan") if v is None else v for v in pts["residual"]]
    cx = [float("nan") if v is None else v for v in spec["curve"]["x"]]
    cy = [float("nan") if v is None else v for v in spec["curve"]["y"]]

    # y in Pa is shown in MPa
    yscale, ylabel = 1.0, spec["y_label"]
    if spec.get("y_unit") == "Pa" and max(abs(v) for v in y if not math.isnan(v)) >= 1e4:
        yscale, ylabel = 1e-6, ylabel.replace("[Pa]", "[MPa]")
    ys = [v * yscale for v in y]
    rs = [v * yscale for v in res]
    cys = [v * yscale for v in cy]

    fig, (ax, axr) = plt.subplots(2, 1, figsize=(7.5, 6.5), sharex=True,
                                  gridspec_kw={"height_ratios": [3, 1], "hspace": 0.06})
    series = pts.get("series")
    if series:
        keys = sorted({s for s in series if s is not None}) + ([None] if None in series else [])
        cmap = plt.get_cmap("viridis")
        # one colour and one marker per series (larger markers first), so rows that coincide stay visible
        markers = ["o", "s", "^", "D", "v", "P", "X", "<", ">"]
        for k, key in enumerate(keys):
            idx = [i for i, s in enumerate(series) if s == key]
            col = cmap(0.0 if len(keys) == 1 else k / (len(keys) - 1) * 0.9)
            mk = markers[k % len(markers)]
            ms = max(3.0, 7.0 - 1.2 * k)
            lab = f"{spec.get('series_label', 'series')} = {fmt_series(key)}"
            ax.plot([x[i] for i in idx], [ys[i] for i in idx], mk, ms=ms, color=col, label=lab, alpha=0.85,
                    mfc="none" if k == 0 and len(keys) > 1 else col)
            axr.plot([x[i] for i in idx], [rs[i] for i in idx], mk, ms=ms * 0.8, color=col, alpha=0.85,
                     mfc="none" if k == 0 and len(keys) > 1 else col)
    else:
        ax.plot(x, ys, "o", ms=4.5, color="tab:blue", label="data", alpha=0.85)
        axr.plot(x, rs, "o", ms=3.5, color="tab:blue", alpha=0.85)
    ax.plot(cx, cys, "-", color="tab:red", lw=1.8, label="fit")
    # optional reference levels (spec "hlines": [{"y": value in y units, "label": text}], `hca plot --hline`)
    for h in spec.get("hlines", []):
        yv = h["y"] * yscale
        ax.axhline(yv, color="0.35", lw=1.0, ls="--", zorder=0)
        ax.annotate(h.get("label", ""), xy=(0.99, yv), xycoords=("axes fraction", "data"), xytext=(0, 2),
                    textcoords="offset points", fontsize=7.5, color="0.3", va="bottom", ha="right")
    axr.axhline(0.0, color="tab:red", lw=1.0)
    if spec.get("logx"):
        ax.set_xscale("log")
    ax.set_ylabel(ylabel)
    axr.set_ylabel("residual" + (" [MPa]" if yscale != 1.0 else ""))
    axr.set_xlabel(spec["x_label"])
    ax.set_title(spec.get("title", ""), fontsize=9)
    ax.grid(True, which="both", alpha=0.25)
    axr.grid(True, which="both", alpha=0.25)
    ax.legend(loc="best", fontsize=8, framealpha=0.85)
    # fitted parameters with their standard errors, beside the plot so they never hide data
    text = "fitted parameters\n" + "\n".join(spec.get("legend", []))
    ax.text(1.02, 1.0, text, transform=ax.transAxes, fontsize=8, family="monospace", va="top", ha="left",
            bbox={"boxstyle": "round", "fc": "white", "ec": "0.6"},
            color="black" if spec.get("constrained", True) else "darkred")
    fig.savefig(prefix + ".png", dpi=150, bbox_inches="tight", metadata={"Software": None})
    fig.savefig(prefix + ".svg", bbox_inches="tight", metadata={"Date": None})
    plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
