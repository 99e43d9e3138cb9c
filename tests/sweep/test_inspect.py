"""A study looked at without SQL: `hca runs`, `hca show RUN_ID|DIR`, `hca export --series`, and
status/export/fit/plot of a study whose base scene is gone (the store alone answers; fit --law
collapse takes the unswept material constants from the stored resolved scenes)."""
import csv
import io
import os
import shutil
import sys

import sweeptest as T

work = T.workdir("inspect")
failures = T.failures
expect = T.expect


# A private copy of the base scene, so that it can be deleted later.
base = os.path.join(work, "base.toml")
shutil.copy(os.path.join(T.DATA, "tiny-scene.toml"), base)
study = os.path.join(work, "look.toml")
open(study, "w").write(f'base = "{base}"\n' + T.GRID.format(name="look", reps=1))
T.hca("sweep", study, "-q", "--jobs", "2", cwd=work)
db = os.path.join(work, "results", "look", "study.sqlite")
ref = T.results(db)

# runs: one line per run, with the swept column and the strength in MPa.
p = T.hca("runs", study, check=False, cwd=work)
lines = [l for l in p.stdout.splitlines() if l and not l.startswith("#")]
expect(p.returncode == 0 and lines[0].split()[:4] == ["point", "run_id", "status", "loading.strain_rate"]
       and len(lines) == 1 + len(ref), "runs STUDY lists every run", p)
row = lines[1].split()
expect(row[1] == ref[0]["run_id"] and row[2] == "ok" and abs(float(row[-1].rstrip("*")) - ref[0]["strength_Pa"] / 1e6) < 1e-3,
       "runs: run id, status and strength of point 0", p)
# the tiny scene at 60-120 1/s is past the quasi-static limit: each strength carries the mark, and
# the footnote names the flag (docs/model.md, "The validity envelope")
expect(all(l.split()[-1].endswith("*") for l in lines[1:]) and "# * strength beyond the model's measured validity "
       "(inertia:peak: inertia number" in p.stdout, "runs: flagged strengths are marked, with the footnote", p)
p2 = T.hca("runs", db, check=False, cwd=work)
expect(p2.stdout.splitlines()[1:] == p.stdout.splitlines()[1:], "runs DB equals runs STUDY", p2)

# show: from the study's store, by a run id prefix, from results/ when nothing is given.
rid = ref[1]["run_id"]
p = T.hca("show", rid[:6], check=False, cwd=work)
expect(p.returncode == 0 and f"run {rid}" in p.stdout and "stages: kick_drift" in p.stdout
       and "strength_Pa" in p.stdout and "loading.strain_rate" in p.stdout and "series: " in p.stdout,
       "show RUN_ID (prefix, found under results/)", p)
p = T.hca("show", rid, "--db", db, check=False)
expect(p.returncode == 0 and f"run {rid}" in p.stdout, "show RUN_ID --db", p)
p = T.hca("show", "0123456789abcdef", "--db", db, check=False)
expect(p.returncode == 2 and "no such run" in p.stderr, "show of an unknown run id", p)
p = T.hca("show", "not-a-run", "--db", db, check=False)
expect(p.returncode == 2 and "not a run id" in p.stderr, "show of something that is not a run id", p)
out = os.path.join(work, "one")
T.hca("run", base, "--set", "run.max_steps=200", "--out", out)
p = T.hca("show", out, check=False)
expect(p.returncode == 0 and "stages: kick_drift" in p.stdout and "series.csv" in p.stdout, "show DIR", p)

# export --series: the run's curve as CSV, equal to the stored series.
p = T.hca("export", "--series", rid, "--db", db, check=False)
rows = list(csv.reader(io.StringIO(p.stdout)))
n = T.query(db, f"SELECT COUNT(DISTINCT idx) FROM series WHERE run_id = '{rid}'")[0][0]
peak = T.query(db, f"SELECT MAX(value) FROM series WHERE run_id = '{rid}' AND name = 'axial_stress_Pa'")[0][0]
expect(p.returncode == 0 and rows[0][:3] == ["time_s", "axial_strain", "axial_stress_Pa"] and len(rows) == n + 1
       and max(float(r[2]) for r in rows[1:]) == peak, "export --series RUN_ID --db", p)
p = T.hca("export", study, "--series", rid, "--out", os.path.join(work, "curve.csv"), check=False, cwd=work)
expect(p.returncode == 0 and len(open(os.path.join(work, "curve.csv")).read().splitlines()) == n + 1,
       "export STUDY --series RUN_ID --out", p)
nos = os.path.join(work, "noseries.toml")
open(nos, "w").write(f'base = "{base}"\n[study]\nname = "noseries"\nseries = false\n')
T.hca("sweep", nos, "-q", cwd=work)
nid = T.query(os.path.join(work, "results", "noseries", "study.sqlite"), "SELECT run_id FROM runs")[0][0]
p = T.hca("export", nos, "--series", nid, check=False, cwd=work)
expect(p.returncode == 2 and "stored no series" in p.stderr, "export --series of a study without series", p)
p = T.hca("export", "--db", db, check=False)
expect(p.returncode == 0 and p.stdout.startswith("point,run_id,status"), "export --db", p)

# Without the base scene: status, export, fit and plot from the store alone.
os.remove(base)
p = T.hca("status", study, check=False, cwd=work)
expect(p.returncode == 0 and "as stored" in p.stdout and f"ok               {len(ref)}" in p.stdout,
       "status without the base scene", p)
p = T.hca("export", study, "--out", os.path.join(work, "r.csv"), check=False, cwd=work)
expect(p.returncode == 0 and len(open(os.path.join(work, "r.csv")).read().splitlines()) == len(ref) + 1,
       "export without the base scene", p)
# (the tiny scene's runs are beyond the quasi-static limit, inertia number 0.1-0.2, so their
# strengths are flagged; the store mechanics tested here keep them: --include-outside-validity)
OUTSIDE = "--include-outside-validity"
p = T.hca("fit", study, "--law", "dilatancy", "--x", "loading.strain_rate", OUTSIDE, check=False, cwd=work)
expect(p.returncode == 0 and "cannot be expanded now" in p.stderr, "fit without the base scene", p)
p = T.hca("plot", study, "--law", "dilatancy", "--x", "loading.strain_rate", OUTSIDE, "--out", os.path.join(work, "pl"),
          check=False, cwd=work)
expect(p.returncode == 0 and os.path.exists(os.path.join(work, "pl.png")), "plot without the base scene", p)
# collapse: needs E, K, phi0, b, sigma_c, K_s, eta ... which this wet study does not sweep.
wet_base = os.path.join(work, "wet.toml")
open(wet_base, "w").write(open(os.path.join(T.DATA, "tiny-scene.toml")).read() + "\n[fluid]\n")
wet = os.path.join(work, "wet-study.toml")
open(wet, "w").write(f'base = "{wet_base}"\n[study]\nname = "wet"\n[[factor]]\nkind = "grid"\n'
                     'key = "solid.permeability"\nlogspace = [1e-18, 1e-12, 7]\n')
T.hca("sweep", wet, "-q", "--jobs", "2", cwd=work)
os.remove(wet_base)
p = T.hca("fit", wet, "--law", "collapse", OUTSIDE, check=False, cwd=work)
expect(p.returncode == 0 and "collapse needs column" not in p.stderr,
       "fit --law collapse finds the unswept material columns in the stored scenes", p)

if failures:
    sys.exit(f"{len(failures)} failed: {failures}")
