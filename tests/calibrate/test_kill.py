"""A calibration killed with SIGKILL and restarted gives the same answer and reruns no stored run.

BOBYQA on 2 data rows, tolerance 0.01. A reference calibration runs to the end in its own store. The same calibration in a second store
is killed (SIGKILL) once 12 runs are stored, then restarted: its parameters and standard errors
must equal the reference's exactly, every run stored before the kill must be taken from the store
(its finished_at and session unchanged), and the restart runs only the rest.
"""
import os
import signal
import sqlite3
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from calibtest import HCA, expect, finish, hca, make_data, report, workdir, write_calibration  # noqa: E402

FINISHED = "('ok','max_strain','max_steps','max_time','timeout','unstable','error')"

d = workdir("kill")
data = make_data(d, rates=[100.0], perms=[1e-16, 1e-12])  # 2 rows: a short calibration
cal = write_calibration(d, data, start=(50e6, 0.7), method="bobyqa", budget=200, extra="tolerance = 0.01")
ref = os.path.join(d, "ref")
hca("calibrate", cal, "--db", os.path.join(ref, "study.sqlite"), "--jobs", "2", "-q", "--no-plot")
r_ref = report(os.path.join(ref, "calibration.json"))

killed = os.path.join(d, "killed")
db = os.path.join(killed, "study.sqlite")
proc = subprocess.Popen([HCA, "calibrate", cal, "--db", db, "--jobs", "2", "-q", "--no-plot"],
                        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
stored = {}
deadline = time.time() + 120
while time.time() < deadline and proc.poll() is None:
    time.sleep(0.05)
    if not os.path.exists(db):
        continue
    try:
        con = sqlite3.connect(f"file:{db}?mode=ro", uri=True, timeout=5)
        n = con.execute(f"SELECT COUNT(*) FROM runs WHERE status IN {FINISHED}").fetchone()[0]
        con.close()
    except sqlite3.Error:
        continue
    if n >= 12:
        proc.send_signal(signal.SIGKILL)
        break
proc.wait()
expect(proc.returncode == -signal.SIGKILL, f"the calibration was killed by SIGKILL (rc {proc.returncode})")
con = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
stored = {rid: (fin, ses) for rid, fin, ses in
          con.execute(f"SELECT run_id, finished_at, session FROM runs WHERE status IN {FINISHED}")}
con.close()
print(f"  {len(stored)} runs stored at the kill")
expect(len(stored) >= 12, "runs were stored before the kill")
p = hca("export", db, check=False)
expect(p.returncode == 0 and p.stdout.count(",ok,") >= len(stored), "`hca export` reads the killed calibration's store", p)

p = hca("calibrate", cal, "--db", db, "--jobs", "2", "-q", "--no-plot", check=False)
expect(p.returncode == 0, "the restarted calibration finishes", p)
r = report(os.path.join(killed, "calibration.json"))
expect([q["value"] for q in r["parameters"]] == [q["value"] for q in r_ref["parameters"]],
       "same parameters as the uninterrupted calibration (exactly)")
expect([q["stderr"] for q in r["parameters"]] == [q["stderr"] for q in r_ref["parameters"]],
       "same standard errors")
runs = r["runs"]
print(f"  restart: {runs['distinct']} distinct runs, {runs['from_store']} from the store, {runs['executed_now']} run now"
      f" (reference: {r_ref['runs']['distinct']} distinct)")
expect(runs["distinct"] == r_ref["runs"]["distinct"], "the same runs were asked")
expect(runs["from_store"] >= len(stored), "every run stored before the kill was taken from the store")
expect(runs["executed_now"] == runs["distinct"] - runs["from_store"], "the restart ran only the rest")
con = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
after = {rid: (fin, ses) for rid, fin, ses in con.execute("SELECT run_id, finished_at, session FROM runs")}
con.close()
rerun = [rid for rid, v in stored.items() if after.get(rid) != v]
expect(not rerun, f"no stored run was rerun ({len(rerun)} changed)")
finish()
