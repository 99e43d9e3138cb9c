"""`hca fit STUDY` leaves out the values beyond the model's measured validity (docs/model.md, "The
validity envelope"), says how many, and keeps them with --include-outside-validity.

The tiny wet sample (tests/sweep/data/tiny-scene.toml with a pore fluid) at 10 and 100 1/s, 6
permeabilities each: at 100 1/s its inertia number is 0.164, beyond the peak's limit 0.045 and
inside the first failure's 0.165; at 10 1/s it is 0.0164, inside both. So:
  * the logistic fit of strength_Pa uses the 6 runs at 10 1/s, and its warning counts the 6 left out;
  * with --include-outside-validity it uses all 12;
  * the fit of first_failure_stress_Pa leaves nothing out (12 points, no such warning);
  * the loader's note names the flag and its numbers.
"""
import json
import os
import shutil
import sys

import sweeptest as T

work = T.workdir("validity-fit")
study = os.path.join(work, "vf.toml")
with open(study, "w") as f:
    f.write(f'''[base]
file = "{os.path.join(T.DATA, "tiny-scene.toml")}"
[base.solid]
porosity = 0.1
pore_pressure_factor = 0.1
[base.fluid]
viscosity = 1e-3
bulk_modulus = 2.2e9
initial_pressure = 0.1e6
[study]
name = "validity-fit"
series = false
[[factor]]
kind = "grid"
key = "loading.strain_rate"
values = [10.0, 100.0]
[[factor]]
kind = "grid"
key = "solid.permeability"
values = [1e-18, 1e-17, 1e-16, 1e-15, 1e-14, 1e-13]
''')
db = os.path.join(work, "store.sqlite")
T.hca("sweep", study, "--db", db, "--jobs", "2", "-q")
fails = []


def check(ok, what):
    print(("ok:   " if ok else "FAIL: ") + what)
    if not ok:
        fails.append(what)


def fit(*more):
    out = os.path.join(work, "fit.json")
    p = T.hca("fit", study, "--db", db, "--law", "logistic", "--json", out, *more, cwd=work)
    return json.load(open(out)), p.stderr


r, err = fit()
n, warn = r["quality"]["n_points"], [w for w in r.get("warnings", []) if "left out" in w]
check(n == 6 and len(warn) == 1 and warn[0].startswith("6 rows left out: their strength_Pa is beyond"),
      f"strength_Pa: {n} points, warning {warn}")
check("6 of 12 runs" in err and "inertia:peak" in err and "0.164 > 0.045" in err,
      f"the loader's note names the flag: {[l for l in err.splitlines() if 'beyond' in l]}")
r, _ = fit("--include-outside-validity")
check(r["quality"]["n_points"] == 12 and not any("left out" in w for w in r.get("warnings", [])),
      f"--include-outside-validity: {r['quality']['n_points']} points, nothing left out")
r, _ = fit("--y", "first_failure_stress_Pa")
check(r["quality"]["n_points"] == 12 and not any("left out" in w for w in r.get("warnings", [])),
      f"first_failure_stress_Pa (inside its limit 0.165): {r['quality']['n_points']} points, nothing left out")
if fails:
    sys.exit(f"{len(fails)} check(s) failed")
shutil.rmtree(work, ignore_errors=True)
print("flagged values are left out of fits and counted")
