"""hca calibrate recovers known parameters from data the engine made at them.

The data: the first-failure stress of the tiny saturated sample at sigma_c = 70 MPa and b = 0.5 over 3 strain rates x 3
permeabilities (A_fluid ~ 1e5 to 1e9 Pa), 1% seeded Gaussian noise, sigma = 1%. The start is
sigma_c = 50 MPa (-29%) and b = 0.7 (+40%). Claims: each parameter within 2 standard errors and
within 3% of the truth; the run count is reported and stays within the budget; eq. 13 through
the model; a second call asks the store and runs nothing. The method is the surrogate (about 100
runs); `test_recover.py bobyqa` checks the plain optimizer (about 290 runs: too slow for ctest).
The first-failure stress, not the peak: at W/d = 10 the peak after the first break scatters by
about 3% under a 1% change of sigma_c (docs/calibrate.md), the first failure is smooth.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from calibtest import TRUE, expect, finish, hca, make_data, report, workdir, write_calibration  # noqa: E402

method = sys.argv[1] if len(sys.argv) > 1 else "surrogate"
d = workdir("recover-" + method)
data = make_data(d)
cal = write_calibration(d, data, start=(50e6, 0.7), method=method)
db = os.path.join(d, "calib.sqlite")
p = hca("calibrate", cal, "--db", db, "--jobs", "2", "--no-plot", check=False)
print(p.stdout)
expect(p.returncode == 0, f"hca calibrate ({method}) exits 0", p)
if p.returncode != 0:
    finish()
r = report(os.path.join(d, "calibration.json"))
for q in r["parameters"]:
    truth = TRUE[q["key"]]
    if q["stderr"] is None:
        expect(False, f"{q['key']} has a standard error")
        continue
    err = q["value"] - truth
    print(f"  {q['key']}: {q['value']:.6g} +- {q['stderr']:.3g} (truth {truth:g}; {100 * err / truth:+.2f}%, "
          f"{err / q['stderr']:+.2f} SE)")
    expect(abs(err) <= 2 * q["stderr"], f"{q['key']} within 2 standard errors of the truth")
    expect(abs(err) <= 0.03 * truth, f"{q['key']} within 3% of the truth")
    expect(abs(q["start"] - truth) >= 0.2 * truth, f"{q['key']}: the start was at least 20% away")
runs = r["runs"]
print(f"  engine runs: {runs['distinct']} distinct ({runs['jacobian']} for the Jacobian), "
      f"{r['optimizer']['evaluations']} parameter vectors; stop: {r['optimizer']['stop']}")
expect(runs["distinct"] <= runs["budget"], "the run count stays within the budget")
expect(runs["executed_now"] == runs["distinct"] and runs["from_store"] == 0, "a fresh store: every run ran once")
expect(r["quality"]["reduced_chi2"] < 3, f"reduced chi2 {r['quality']['reduced_chi2']:.3g} near 1 (1% noise, sigma 1%)")
expect(r["logistic"] is not None, "eq. 13 fitted through the calibrated model")
expect(r["converged"] is True, f"converged, with a reason ({r['reason']!r})")
expect(all(q["identified"] for q in r["parameters"]), "every parameter identified (none at a bound)")
# A second call: every run is in the store; the same answer, no engine run.
p2 = hca("calibrate", cal, "--db", db, "--jobs", "2", "--no-plot", "--out", os.path.join(d, "again"), check=False)
r2 = report(os.path.join(d, "again", "calibration.json"))
expect(r2["runs"]["executed_now"] == 0 and r2["runs"]["from_store"] == runs["distinct"],
       f"a repeated calibration runs nothing ({r2['runs']['executed_now']} run, {r2['runs']['from_store']} from the store)")
expect([q["value"] for q in r2["parameters"]] == [q["value"] for q in r["parameters"]], "and gives the same answer")
finish()
