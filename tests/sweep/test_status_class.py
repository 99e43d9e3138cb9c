"""A run's status is read by its class (engine/protocol.hpp: finished, not_fitted, failed), which the
store keeps beside it (runs.status_class, schema 4):
* a store of schema 3 is migrated by the first writer, and every stored run gets the class of its
  status; the results view shows it last;
* a fresh sweep records the class of each run it finishes: ok -> finished, a run stopped at
  run.max_strain -> not_fitted, a run whose set-up fails (error: explicit filtration past its
  sub-step limit) -> failed, and `--rerun-failed` reruns exactly the failed class;
* a merge of a schema-3 input (the committed results/fig5-resolution store) fills the class of the
  runs it takes from it."""
import os
import shutil
import sqlite3
import sys

import sweeptest as T

work = T.workdir("status-class")
failures = 0
CLASS = {"ok": "finished", "max_strain": "not_fitted", "max_time": "not_fitted", "max_steps": "not_fitted",
         "timeout": "failed", "unstable": "failed", "error": "failed", "fluid_unconverged": "failed",
         "stage1_failure": "failed", "drop_without_band": "not_fitted"}


def expect(cond, what):
    global failures
    print(("ok: " if cond else "FAIL: ") + what)
    failures += 0 if cond else 1


def columns(db, table):
    con = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
    cols = [r[1] for r in con.execute(f"PRAGMA table_info({table})")]
    con.close()
    return cols


old = os.path.join(T.ROOT, "results", "fig5-resolution", "study.sqlite")
expect(T.query(old, "PRAGMA user_version")[0][0] == 3 and "status_class" not in columns(old, "runs"),
       "the committed store is schema 3, without status_class")

# ---- a fresh sweep: finished, not_fitted and failed ----
with open(os.path.join(T.DATA, "tiny-scene.toml")) as f:
    wet = f.read() + '\n[fluid]\nviscosity = 1e-3\nfiltration = "explicit"\n'
with open(os.path.join(work, "wet.toml"), "w") as f:
    f.write(wet)
study = os.path.join(work, "s.toml")
with open(study, "w") as f:
    f.write(f'base = "{os.path.join(work, "wet.toml")}"\n' + """
[study]
name = "s"
[[factor]]
kind = "grid"
key = "run.max_strain"
values = [0.0005, 0.02]
[[factor]]
kind = "grid"
key = "solid.permeability"
values = [1e-15, 1e-6]
""")
p = T.hca("sweep", study, "--jobs", "2", "-q", cwd=work, check=False)
sdb = os.path.join(work, "results", "s", "study.sqlite")
got = {(s, c) for s, c in T.query(sdb, "SELECT status, status_class FROM runs")}
expect(got == {("ok", "finished"), ("max_strain", "not_fitted"), ("error", "failed")},
       f"the sweep recorded each status with its class: {sorted(got)}")
before = dict(T.query(sdb, "SELECT run_id, session FROM runs"))
T.hca("sweep", study, "--rerun-failed", "-q", cwd=work, check=False)
after = T.query(sdb, "SELECT run_id, status_class, session FROM runs")
rerun = sorted(c for r, c, n in after if n != before[r])  # a rerun run carries the new session
expect(rerun == ["failed", "failed"], f"--rerun-failed reran the failed class only: {rerun}")

# ---- migration of a schema-3 store by a writer (a sweep with nothing to run) ----
# The committed schema-3 store is of an older model version, whose design a sweep refuses (run ids
# hash the model version): the schema-3 store here is the fresh one above with what schema 4 added
# taken away (runs.status_class and runs.derived; a results view without status_class).
db = os.path.join(work, "old", "study.sqlite")
os.makedirs(os.path.dirname(db))
shutil.copy(sdb, db)
con = sqlite3.connect(db)
con.executescript("""DROP VIEW results;
ALTER TABLE runs DROP COLUMN status_class;
ALTER TABLE runs DROP COLUMN derived;
CREATE VIEW results AS SELECT p.idx AS point, r.run_id AS run_id, r.status AS status FROM points p JOIN runs r USING (run_id);
PRAGMA user_version = 3;""")
con.close()
expect("status_class" not in columns(db, "runs"), "the store is schema 3, without status_class")
p = T.hca("sweep", study, "--db", db, "-q", cwd=work, check=False)
expect(p.returncode == 0, f"a sweep with nothing to run migrates it (exit {p.returncode}: {p.stderr[-300:]})")
rows = T.query(db, "SELECT status, status_class FROM runs")
expect(T.query(db, "PRAGMA user_version")[0][0] == 4 and len(rows) == 4, f"schema 4, {len(rows)} runs")
expect(all(c == CLASS.get(s) for s, c in rows), f"every run has its status's class: {sorted(set(rows))}")
expect(columns(db, "results")[-1] == "status_class", "the results view shows status_class last")

# ---- a merge of a schema-3 input (the committed store) ----
shard = os.path.join(work, "shard", "study.sqlite")
os.makedirs(os.path.dirname(shard))
shutil.copy(old, shard)
out = os.path.join(work, "merged.sqlite")
p = T.hca("merge", out, shard, check=False)
rows = T.query(out, "SELECT status, status_class FROM runs")
expect(p.returncode == 0 and len(rows) == 5 and all(c == CLASS.get(s) for s, c in rows),
       f"a merge of a schema-3 input fills the class (exit {p.returncode}): {sorted(set(rows))} {p.stderr[-300:]}")

if failures:
    sys.exit(f"FAIL: {failures} check(s)")
