"""A sweep killed with SIGKILL mid-run and restarted re-runs only the unfinished points; its final
results table equals an uninterrupted run's (exact equality of every deterministic column);
PRAGMA integrity_check is ok."""
import os
import signal
import subprocess
import sqlite3
import sys
import time

import sweeptest as T

work = T.workdir("resume")
study = T.write_study(os.path.join(work, "r.toml"), T.GRID.format(name="resume", reps=6))  # 24 runs
db, ref = os.path.join(work, "killed", "study.sqlite"), os.path.join(work, "ref", "study.sqlite")

p = subprocess.Popen([T.HCA, "sweep", study, "--db", db, "--jobs", "1"], stdout=subprocess.DEVNULL,
                     stderr=subprocess.DEVNULL)
done_at_kill = -1
t0 = time.time()
while time.time() - t0 < 30:
    time.sleep(0.02)
    if p.poll() is not None:
        break
    try:
        n = T.query(db, "SELECT COUNT(*) FROM runs WHERE status = 'ok'")[0][0]
    except sqlite3.Error:
        continue
    if n >= 5:
        os.kill(p.pid, signal.SIGKILL)
        p.wait()
        break
if p.returncode != -signal.SIGKILL:
    sys.exit(f"FAIL: could not kill the sweep mid-run (rc {p.returncode}); runs too fast?")
finished = {r[0] for r in T.query(db, "SELECT run_id FROM runs WHERE status = 'ok'")}
total = T.query(db, "SELECT COUNT(*) FROM runs")[0][0]
print(f"killed with {len(finished)} of {total} runs finished")
assert 0 < len(finished) < total
assert T.query(db, "PRAGMA integrity_check")[0][0] == "ok"

r = T.hca("sweep", study, "--db", db, "--jobs", "1")
assert f"{total - len(finished)} to run, {len(finished)} already done" in r.stderr, r.stderr
# Runs finished before the kill are untouched (session 1); the others ran in session 2.
s1 = {x[0] for x in T.query(db, "SELECT run_id FROM runs WHERE session = 1")}
s2 = {x[0] for x in T.query(db, "SELECT run_id FROM runs WHERE session = 2")}
assert s1 == finished, (len(s1), len(finished))
assert len(s2) == total - len(finished) and not (s1 & s2)
assert T.query(db, "PRAGMA integrity_check")[0][0] == "ok"
print("ok: the restart ran only the", len(s2), "unfinished runs; integrity ok")

T.hca("sweep", study, "--db", ref, "--jobs", "2")
T.same_table(T.results(db), T.results(ref), "killed+resumed vs uninterrupted results")
# A third invocation runs nothing.
r = T.hca("sweep", study, "--db", db)
assert "0 to run" in r.stderr
# A changed study that drops stored runs is refused (exit 2, nothing rewritten) unless --force (a
# study that only grows continues: test_grow.py). The strength ratio 3 is the default, so 2.5 and
# 3.5 give every point new physics (a dry scene: a fluid-only key such as the porosity is refused).
with open(study, "a") as f:
    f.write('[[factor]]\nkind = "grid"\nkey = "solid.strength_ratio"\nvalues = [2.5, 3.5]\n')
r = T.hca("sweep", study, "--db", db, check=False)
assert r.returncode == 2 and "the study changed since its sweep started" in r.stderr, r.stderr
assert T.query(db, "SELECT COUNT(*) FROM points")[0][0] == total
print("ok: changed study refused:", r.stderr.strip().splitlines()[-1][:160])
