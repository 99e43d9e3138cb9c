#!/usr/bin/python3
"""Stress-strain curve of one run: plot_curve.py RUN_DIR -> RUN_DIR/stress_strain.{png,svg}."""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(run_dir):
    with open(os.path.join(run_dir, "series.csv")) as f:
        rows = list(csv.DictReader(f))
    with open(os.path.join(run_dir, "summary.json")) as f:
        summary = json.load(f)
    strain = [100 * float(r["axial_strain"]) for r in rows]
    stress = [1e-6 * float(r["axial_stress_Pa"]) for r in rows]
    out = summary["outcomes"]
    fig, ax = plt.subplots(figsize=(6, 4.2))
    ax.plot(strain, stress, "-", lw=1.5, label="platen stress")
    if out.get("strength_Pa") is not None:
        ax.plot([100 * out["strain_at_peak"]], [1e-6 * out["strength_Pa"]], "o",
                label=f"peak {1e-6 * out['strength_Pa']:.2f} MPa")
    sc = summary["scene"].get("solid.compressive_strength")
    if sc:
        ax.axhline(1e-6 * sc, color="grey", ls="--", lw=1, label=f"$\\sigma_c$ = {1e-6 * sc:.0f} MPa")
    ax.set_xlabel("axial strain (%)")
    ax.set_ylabel("axial stress (MPa)")
    ax.set_title(f"{summary['scene']['scene.kind']} run {summary['run_id']} ({out['status']})")
    ax.legend(loc="lower right")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(run_dir, f"stress_strain.{ext}"), dpi=130)


if __name__ == "__main__":
    main(sys.argv[1])
