"""Failures are data: timeouts are stored with status and message (outcomes withheld from the
results view), the sweep goes on; resume skips them, --rerun-failed reruns them; policy abort exits
1, policy retry re-attempts. Dry run lists points and writes nothing; export writes CSV."""
import csv
import os

import sweeptest as T

work = T.workdir("failures")
body = T.GRID.format(name="fail", reps=1)
study = T.write_study(os.path.join(work, "f.toml"), body, base="tiny-timeout-scene.toml")
db = os.path.join(work, "f.sqlite")

r = T.hca("sweep", study, "--dry-run", "--db", db)
assert r.stdout.count(" new ") == 4 and not os.path.exists(db), r.stdout
r = T.hca("sweep", study, "--db", db)
rows = T.results(db)
assert [x["status"] for x in rows] == ["timeout"] * 4, rows
assert all(x["message"].startswith("exceeded output.max_wall_s") for x in rows)
assert all(x.get("strength_Pa") is None for x in rows)
assert T.query(db, "SELECT COUNT(*) FROM runs WHERE failed_outcomes IS NOT NULL")[0][0] == 4
print("ok: 4 timeouts stored as data")
assert "0 to run" in T.hca("sweep", study, "--db", db).stderr
r = T.hca("sweep", study, "--db", db, "--rerun-failed")
assert "4 to run" in r.stderr
assert T.query(db, "SELECT MAX(session) FROM runs")[0][0] == 3
r = T.hca("status", study, "--db", db)
assert "timeout          4" in r.stdout, r.stdout

abort = T.write_study(os.path.join(work, "a.toml"), body.replace("[study]", '[study]\npolicy = "abort"'),
                      base="tiny-timeout-scene.toml")
r = T.hca("sweep", abort, "--db", os.path.join(work, "a.sqlite"), "--jobs", "1", check=False)
assert r.returncode == 1 and "policy abort" in r.stderr, r.stderr
assert T.query(os.path.join(work, "a.sqlite"), "SELECT COUNT(*) FROM runs WHERE status = 'pending'")[0][0] == 3
print("ok: policy abort stops after the first failure, exit 1")

retry = T.write_study(os.path.join(work, "t.toml"),
                      body.replace("[study]", '[study]\npolicy = "retry"\nretries = 2'),
                      base="tiny-timeout-scene.toml")
T.hca("sweep", retry, "--db", os.path.join(work, "t.sqlite"))
att = T.query(os.path.join(work, "t.sqlite"), "SELECT DISTINCT attempts FROM runs")
assert att == [(3,)], att
print("ok: policy retry 2 makes 3 attempts")

ok_study = T.write_study(os.path.join(work, "ok.toml"), body)
okdb = os.path.join(work, "ok.sqlite")
T.hca("sweep", ok_study, "--db", okdb)
out = os.path.join(work, "ok.csv")
T.hca("export", okdb, "--out", out)
rows = list(csv.DictReader(open(out)))
assert len(rows) == 4 and "loading.strain_rate" in rows[0] and float(rows[0]["strength_Pa"]) > 1e7
print("ok: export CSV has", len(rows), "rows and columns", list(rows[0])[:5], "...")
