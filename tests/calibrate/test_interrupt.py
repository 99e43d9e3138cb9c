"""An interrupted calibration says how to resume, and its store reads like a study's meanwhile.

BOBYQA on the tiny saturated sample (9 rows, tests/calibrate/calibtest.py):
* SIGINT once at least 12 runs are stored (one evaluation is 9 runs): exit 130, stderr names the
  store and the command that resumes; `hca runs`, `hca export` and `hca report` read the store;
  `hca status CALIB.toml` shows the runs, the budget and the last chi2; the printed command
  resumes and finishes;
* SIGTERM as soon as 2 runs are stored, inside the first evaluation: exit 143, and `hca export`
  still reads the store (its results view exists from the first point on).
"""
import os
import re
import signal
import sqlite3
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from calibtest import HCA, expect, finish, hca, make_data, workdir, write_calibration  # noqa: E402

FINISHED = "('ok','max_strain','max_steps','max_time','timeout','unstable','error')"

d = workdir("interrupt")
data = make_data(d)
cal = write_calibration(d, data, start=(50e6, 0.7), method="bobyqa", budget=400, extra="tolerance = 1e-4")


def stored_runs(db):
    try:
        con = sqlite3.connect(f"file:{db}?mode=ro", uri=True, timeout=5)
        n = con.execute(f"SELECT COUNT(*) FROM runs WHERE status IN {FINISHED}").fetchone()[0]
        con.close()
        return n
    except sqlite3.Error:
        return 0


def interrupt(db, sig, after):
    """Starts the calibration, sends `sig` once `after` runs are stored; returns (rc, stderr)."""
    proc = subprocess.Popen([HCA, "calibrate", cal, "--db", db, "--no-plot"], stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 120
    while time.time() < deadline and proc.poll() is None:
        time.sleep(0.02)
        if os.path.exists(db) and stored_runs(db) >= after:
            proc.send_signal(sig)
            break
    _, err = proc.communicate()
    return proc.returncode, err


db = os.path.join(d, "int", "study.sqlite")
rc, err = interrupt(db, signal.SIGINT, 12)
print(err[-600:])
expect(rc == 130, f"SIGINT: exit 130 (rc {rc})")
expect("hca calibrate: interrupted (SIGINT)" in err and db in err, "SIGINT: stderr says so and names the store")
m = re.search(r"Resume with:\n  (.*)\n", err)
expect(m is not None and m.group(1).startswith("hca calibrate "), "SIGINT: stderr gives the command that resumes")
n = stored_runs(db)
for cmd in (["runs", db], ["export", db], ["report", db]):
    p = hca(*cmd, check=False)
    expect(p.returncode == 0, f"`hca {cmd[0]}` reads the interrupted calibration's store ({n} runs)", p)
p = hca("export", db, check=False)
expect(p.stdout.count("\n") - 1 >= n and ",ok," in p.stdout, "its results view lists the stored runs", p)
p = hca("status", cal, "--db", db, check=False)
print(p.stdout)
expect(p.returncode == 0 and "budget 400" in p.stdout and "last chi2" in p.stdout and "not finished" in p.stdout,
       "`hca status CALIB.toml` shows the runs, the budget and the last chi2", p)
if m:
    words = m.group(1).split()
    p = hca(*words[1:], "--no-plot", check=False)
    expect(p.returncode == 0, "the printed command resumes and finishes", p)
    p = hca("status", cal, "--db", db, check=False)
    expect("finished 20" in p.stdout, "and status then shows a finished session", p)

db = os.path.join(d, "term", "study.sqlite")
rc, err = interrupt(db, signal.SIGTERM, 2)
expect(rc == 143, f"SIGTERM: exit 143 (rc {rc})")
expect("hca calibrate: interrupted (SIGTERM)" in err, "SIGTERM: stderr says so")
p = hca("export", db, check=False)
expect(p.returncode == 0 and ",ok," in p.stdout, "a calibration stopped inside its first evaluation: the store reads", p)
finish()
