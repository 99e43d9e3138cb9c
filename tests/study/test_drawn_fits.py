"""Drawn fits must not invent features: every eq. 15 line a committed shear figure draws stays,
between neighbouring data points, within its fit's residual scale of the band of those points.

The reports (`hca report`, app/report_shear.cpp `fit_line`) record each fitted curve in report.json
"drawn_fits": its points, the fit at the points, the number of free parameters, the line on its
grid, and whether the figure draws it. This test recomputes, independently of the report's code:

  * the residual scale s = max |y_i - fit_i|, the fit's largest absolute residual at its points (a
    line may be as far outside a gap's band as it is from its worst point, and no farther);
  * the line's excursion: over the line's grid points between x_i and x_i+1, how far it leaves
    [min(y_i, y_i+1), max(y_i, y_i+1)];

and checks that every line marked drawn has excursion <= s and is in the figure's spec
(<figure>.figure.json: a series with the line's A' grid and its tau_c up to one factor), and that a line marked not drawn is not.
It reads every results/*/report.json that has "drawn_fits"; at least one committed figure must
draw a line, so the test cannot pass on nothing. It also recomputes the check for the six-parameter
fit of each curve (the line the figures drew before they drew the selected fit) and requires it to
fail where the issue saw the invented bend: results/fig7a-full-h2GPa, sigma_N = 20 MPa, waterproof
surfaces, between 1e3 and 1e4 MPa.
"""
import glob
import json
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
REL = 1e-9  # the A' grid compared between report.json and the figure spec (MPa there, Pa here)

fails, drawn_total, seen = [], 0, 0
seen_bend = False


def check(ok, what):
    print(("ok:   " if ok else "FAIL: ") + what)
    if not ok:
        fails.append(what)


def excursion(px, py, lx, ly):
    worst = 0.0
    for x, y in zip(lx, ly):
        if not (px[0] <= x <= px[-1]):
            continue
        i = max(0, next(k for k, v in enumerate(px) if v >= x) - 1)
        lo, hi = min(py[i], py[i + 1]), max(py[i], py[i + 1])
        worst = max(worst, lo - y, y - hi)
    return worst


def in_spec(spec, grid_mpa, tau):
    """Whether the figure spec has a series on the line's A' grid whose y is the line's tau_c times
    one factor (1e-6 in Fig. 5a, 1 / tau_c(k = 0) in Fig. 7)."""
    for panel in spec.get("panels", []):
        for s in panel.get("series", []):
            xs, ys = s.get("x", []), s.get("y", [])
            if len(xs) != len(grid_mpa) or len(ys) != len(tau):
                continue
            if not all(abs(a - b) <= REL * abs(b) for a, b in zip(xs, grid_mpa)):
                continue
            k = ys[0] / tau[0]
            if all(abs(y - k * t) <= 1e-9 * abs(k * t) for y, t in zip(ys, tau)):
                return True
    return False


for rep in sorted(glob.glob(os.path.join(ROOT, "results", "*", "report.json"))):
    fits = json.load(open(rep)).get("drawn_fits")
    if not fits:
        continue
    folder = os.path.dirname(rep)
    name = os.path.basename(folder)
    for f in fits:
        seen += 1
        p = f["points"]
        px, py, pf = p["a_prime_Pa"], p["tau_Pa"], p["fit_tau_Pa"]
        s = max(abs(a - b) for a, b in zip(py, pf))
        e = excursion(px, py, f["line"]["a_prime_Pa"], f["line"]["tau_Pa"])
        six = f["six_parameter"]
        s6 = max(abs(a - b) for a, b in zip(py, six["fit_tau_Pa"]))
        e6 = excursion(px, py, f["line"]["a_prime_Pa"], six["line_tau_Pa"])
        if name == "fig7a-full-h2GPa" and f["curve"].startswith("σN = 20 MPa") and "impermeable" in f["curve"]:
            bent = e6 > s6
            check(bent, f"{name}: {f['curve']}: the six-parameter line fails the check ({e6 / 1e6:.4g} > {s6 / 1e6:.4g} MPa), "
                  "as the issue saw")
            seen_bend = True
        spec_file = os.path.join(folder, f["figure"] + ".figure.json")
        spec = json.load(open(spec_file)) if os.path.exists(spec_file) else {}
        drawn_in_spec = in_spec(spec, [a / 1e6 for a in f["line"]["a_prime_Pa"]], f["line"]["tau_Pa"])
        label = f"{name}: {f['figure']} {f['curve']} ({f['used']})"
        check(abs(e - f["excursion_Pa"]) <= 1e-6 * max(1.0, s), f"{label}: excursion {e / 1e6:.4g} MPa recomputed "
              f"(report: {f['excursion_Pa'] / 1e6:.4g}), residual scale {s / 1e6:.4g} MPa (report: "
              f"{f['residual_scale_Pa'] / 1e6:.4g})")
        if f["drawn"]:
            drawn_total += 1
            check(e <= s, f"{label}: drawn, and within its residual scale of every gap's band ({e / 1e6:.4g} <= {s / 1e6:.4g} MPa)")
            check(drawn_in_spec, f"{label}: drawn, and in {os.path.basename(spec_file)}")
        else:
            check(not drawn_in_spec, f"{label}: not drawn ({f.get('why_not_drawn', '')}), and not in the figure")

check(seen_bend, "the issue's curve (fig7a-full-h2GPa, sigma_N = 20 MPa, waterproof) is among the reports")
check(drawn_total >= 1, f"{drawn_total} drawn lines of {seen} fitted curves in the committed reports (at least 1)")
if fails:
    sys.exit(f"{len(fails)} check(s) failed")
print("every drawn fit stays within its residual scale of its points")
