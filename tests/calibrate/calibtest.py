"""Helpers of the calibration tests (driven by ctest; see CMakeLists.txt)."""
import csv
import json
import os
import random
import sqlite3
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "sweep"))
import sweeptest  # noqa: E402  (hca(), workdir(): the sweep tests' helpers)
from sweeptest import HCA, hca  # noqa: E402,F401
DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data")
SCENE = os.path.join(DATA, "tiny-wet.toml")

# The known parameters the data are made at, and the conditions: 3 strain rates x 3
# permeabilities, from nearly drained (A_fluid ~ 1e5 Pa) to nearly undrained (~ 1e9 Pa).
TRUE = {"solid.compressive_strength": 70e6, "solid.pore_pressure_factor": 0.5}
RATES = [50.0, 100.0, 200.0]
PERMS = [1e-16, 1e-14, 1e-12]


def workdir(name):
    return sweeptest.workdir(name, "calib")


def make_data(d, noise=0.01, seed=7, rates=RATES, perms=PERMS):
    """The engine's own strengths at TRUE over the conditions (a study swept by `hca sweep`), with
    seeded Gaussian noise of `noise` (relative) and that sigma; returns the CSV path."""
    study = os.path.join(d, "truth.toml")
    with open(study, "w") as f:
        f.write(f'base = "{SCENE}"\n[study]\nname = "truth"\n')
        for k, v in TRUE.items():
            f.write(f'[[factor]]\nkind = "grid"\nkey = "{k}"\nvalues = [{v!r}]\n')
        f.write(f'[[factor]]\nkind = "grid"\nkey = "loading.strain_rate"\nvalues = {list(rates)!r}\n')
        f.write(f'[[factor]]\nkind = "grid"\nkey = "solid.permeability"\nvalues = {list(perms)!r}\n')
    db = os.path.join(d, "truth.sqlite")
    hca("sweep", study, "--db", db, "--jobs", "2", "-q")
    con = sqlite3.connect(db)
    rows = con.execute('SELECT "loading.strain_rate", "solid.permeability", first_failure_stress_Pa, status FROM results '
                       'ORDER BY point').fetchall()
    con.close()
    rng = random.Random(seed)
    path = os.path.join(d, "data.csv")
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["loading.strain_rate", "solid.permeability", "first_failure_stress_Pa", "sigma_Pa"])
        for rate, perm, s, status in rows:
            assert status == "ok", (rate, perm, status)
            w.writerow([repr(rate), repr(perm), repr(s * (1 + noise * rng.gauss(0, 1))), repr(noise * s)])
    return path


def write_calibration(d, data, start, budget=400, method="surrogate", name="calib", extra=""):
    path = os.path.join(d, f"{name}.toml")
    with open(path, "w") as f:
        f.write(f'base = "{SCENE}"\n[calibrate]\nname = "{name}"\ndata = "{data}"\noutcome = "first_failure_stress_Pa"\n'
                f'sigma = "sigma_Pa"\nmethod = "{method}"\nbudget = {budget}\n{extra}\n'
                f'[[parameter]]\nkey = "solid.compressive_strength"\nstart = {start[0]!r}\nbounds = [30e6, 150e6]\n'
                f'[[parameter]]\nkey = "solid.pore_pressure_factor"\nstart = {start[1]!r}\nbounds = [0.05, 1.0]\n')
    return path


def report(path):
    with open(path) as f:
        return json.load(f)


failures = []


def expect(cond, what, p=None):
    if cond:
        print(f"ok: {what}")
    else:
        failures.append(what)
        print(f"FAIL: {what}" + (f"\n  rc={p.returncode}\n  stdout: {p.stdout[:1500]}\n  stderr: {p.stderr[:1500]}"
                                 if p else ""))


def finish():
    if failures:
        print(f"{len(failures)} check(s) failed")
        sys.exit(1)
    print("all checks passed")
