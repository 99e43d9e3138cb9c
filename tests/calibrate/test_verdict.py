"""hca calibrate says when its answer is not an answer (calibration.json `converged` and `reason`).

Three calibrations of the tiny saturated sample against the engine's own first-failure stresses
(tests/calibrate/calibtest.py: sigma_c = 70 MPa, b = 0.5, 9 rows, 1 % noise and sigma):
* budget: BOBYQA with a budget of 60 runs (36 of them kept for the Jacobian) stops on the budget:
  `converged` is false, the reason names the budget, and the table says NOT converged;
* bound: the measured values 10x too high: the strength runs to its upper bound (150 MPa). That
  parameter has no standard error ("at bound, not identified"), `converged` is false with the
  bound in the reason, and the reduced chi2 (far above 3) brings the warning that the model does
  not fit the data within its sigma;
* the recovered calibration (test_recover.py) is `converged` true.
"""
import csv
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from calibtest import expect, finish, hca, make_data, report, workdir, write_calibration  # noqa: E402

d = workdir("verdict")
data = make_data(d)

# The budget reached before the tolerance.
cal = write_calibration(d, data, start=(50e6, 0.7), method="bobyqa", budget=60, name="budget")
p = hca("calibrate", cal, "--db", os.path.join(d, "budget.sqlite"), "--no-plot", "--out", os.path.join(d, "budget"),
        check=False)
print(p.stdout)
expect(p.returncode == 0, "a calibration stopped by its budget still reports (exit 0)", p)
r = report(os.path.join(d, "budget", "calibration.json"))
expect(r["converged"] is False, f"budget: converged is false ({r['converged']})")
expect("run budget reached" in r["reason"] and r["reason"].startswith("not converged"),
       f"budget: the reason names the budget ({r['reason']!r})")
expect("verdict: NOT converged" in p.stdout, "budget: the table says NOT converged", p)

# The data 10x too high: the strength ends at its bound.
high = os.path.join(d, "high.csv")
with open(data) as f, open(high, "w", newline="") as g:
    rows = list(csv.reader(f))
    w = csv.writer(g)
    w.writerow(rows[0])
    for row in rows[1:]:
        w.writerow(row[:2] + [repr(10 * float(row[2])), repr(10 * float(row[3]))])
cal = write_calibration(d, high, start=(50e6, 0.7), budget=200, name="bound")
p = hca("calibrate", cal, "--db", os.path.join(d, "bound.sqlite"), "--jobs", "2", "--no-plot", "--out",
        os.path.join(d, "bound"), check=False)
print(p.stdout)
expect(p.returncode == 0, "a calibration at a bound still reports (exit 0)", p)
r = report(os.path.join(d, "bound", "calibration.json"))
sc = next(q for q in r["parameters"] if q["key"] == "solid.compressive_strength")
expect(sc["at_bound"] and abs(sc["value"] - 150e6) < 1e-3 * 150e6, f"bound: sigma_c at its upper bound ({sc['value']:.6g})")
expect(sc["stderr"] is None and sc["relative_stderr"] is None and sc["identified"] is False,
       f"bound: no standard error at the bound (stderr {sc['stderr']}, identified {sc['identified']})")
for q in r["parameters"]:
    expect(q["identified"] == (not q["at_bound"]) and (q["stderr"] is None) == q["at_bound"],
           f"bound: {q['key']} has a standard error exactly when it is not at a bound")
expect(r["converged"] is False and "ended at a bound: not identified" in r["reason"],
       f"bound: converged is false, with the bound in the reason ({r['reason']!r})")
expect("at bound, not identified" in p.stdout, "bound: the table says 'at bound, not identified'", p)
rc = r["quality"]["reduced_chi2"]
expect(rc > 3 and any(w.startswith("the model does not fit the data within its sigma") for w in r["warnings"]),
       f"bound: reduced chi2 {rc:.3g} > 3 brings the misfit warning")
finish()
