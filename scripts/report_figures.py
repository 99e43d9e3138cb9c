#!/usr/bin/python3
"""Figures of `hca report` (app/report_command.cpp): one spec (JSON) in, PREFIX.png and PREFIX.svg out.

Usage: report_figures.py SPEC.json PREFIX

Spec: {"title": str, "ncols": int, "panel_size": [w, h] (inches),
       "panels": [{"title", "x_label", "y_label", "logx": bool,
                   "series": [{"x": [...], "y": [...], "label": str or null, "style": "o" | "-" | "o-" | "--" | ...,
                               "color": str or null, "ms": float,
                               "c": [...] (optional: colour each point by this value, with a colour bar),
                               "cmap": str, "clabel": str, "vmin": float, "vmax": float}],
                   "hlines": [{"y": value, "label": str}]}]}
Values are plotted as given (the report converts Pa to MPa itself).
"""
import json
import math
import sys

import matplotlib

matplotlib.use("Agg")
# the same figure gives the same SVG (no date, fixed element ids), so a redrawn figure diffs only where it changed
matplotlib.rcParams["svg.hashsalt"] = "hca"
import matplotlib.pyplot as plt  # noqa: E402


def clean(v):
    return [float("nan") if x is None else x for x in v]


def main(argv):
    if len(argv) != 3:
        sys.stderr.write(__doc__)
        return 2
    with open(argv[1]) as f:
        spec = json.load(f)
    panels = spec["panels"]
    ncols = max(1, min(spec.get("ncols", len(panels)), len(panels)))
    nrows = math.ceil(len(panels) / ncols)
    w, h = spec.get("panel_size", [5.0, 3.8])
    fig, axes = plt.subplots(nrows, ncols, figsize=(w * ncols, h * nrows), squeeze=False)
    for k, p in enumerate(panels):
        ax = axes[k // ncols][k % ncols]
        mappable = None
        for s in p.get("series", []):
            x, y = clean(s["x"]), clean(s["y"])
            style = s.get("style", "o")
            if s.get("c") is not None:
                mappable = ax.scatter(x, y, c=clean(s["c"]), cmap=s.get("cmap", "viridis"), s=s.get("ms", 5.0) ** 2,
                                      vmin=s.get("vmin"), vmax=s.get("vmax"), label=s.get("label"),
                                      edgecolors="none", alpha=0.85, zorder=3)
                clabel = s.get("clabel", "")
            else:
                kw = {"label": s.get("label"), "ms": s.get("ms", 4.5), "lw": s.get("lw", 1.5)}
                if s.get("color"):
                    kw["color"] = s["color"]
                if s.get("mfc"):
                    kw["mfc"] = s["mfc"]
                ax.plot(x, y, style, alpha=s.get("alpha", 0.9), **kw)
        for hl in p.get("hlines", []):
            ax.axhline(hl["y"], color="0.35", lw=1.0, ls="--", zorder=0)
            ax.annotate(hl.get("label", ""), xy=(0.99, hl["y"]), xycoords=("axes fraction", "data"), xytext=(0, 2),
                        textcoords="offset points", fontsize=7.5, color="0.3", va="bottom", ha="right")
        if p.get("logx"):
            ax.set_xscale("log")
        ax.set_xlabel(p.get("x_label", ""))
        ax.set_ylabel(p.get("y_label", ""))
        ax.set_title(p.get("title", ""), fontsize=9)
        ax.grid(True, which="both", alpha=0.25)
        if any(s.get("label") for s in p.get("series", [])):
            ax.legend(loc=p.get("legend_loc", "best"), fontsize=7.5, framealpha=0.85)
        if mappable is not None:
            cb = fig.colorbar(mappable, ax=ax, pad=0.02)
            cb.set_label(clabel, fontsize=8)
    for k in range(len(panels), nrows * ncols):
        axes[k // ncols][k % ncols].set_visible(False)
    if spec.get("title"):
        fig.suptitle(spec["title"], fontsize=10)
    fig.tight_layout()
    fig.savefig(argv[2] + ".png", dpi=130, bbox_inches="tight", metadata={"Software": None})
    fig.savefig(argv[2] + ".svg", bbox_inches="tight", metadata={"Date": None})
    plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
