"""`mpirun -n 2 hca calibrate` farms each batch's runs over the worker ranks (rank 0 the only
writer) and gives the thread pool's answer bit for bit; a worker rank of `mpirun -n 3` killed
mid-run loses no stored run, and the calibration resumes (here on the thread pool) to the same
answer.

The surrogate on 2 data rows of the tiny saturated sample (22 runs). Skipped (exit 77 at the end)
when mpirun is absent.
"""
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from calibtest import HCA, expect, finish, hca, make_data, report, workdir, write_calibration  # noqa: E402
from mpi_faults import MPI_ENV, finished_runs, kill_when, rank_pid  # noqa: E402  (tests/sweep)

mpirun = shutil.which("mpirun")
if not mpirun:
    print("mpirun not found: skipped")
    sys.exit(77)
d = workdir("mpi")
data = make_data(d, rates=[100.0], perms=[1e-16, 1e-12])
cal = write_calibration(d, data, start=(50e6, 0.7), budget=200)
hca("calibrate", cal, "--db", os.path.join(d, "pool", "study.sqlite"), "--jobs", "1", "-q", "--no-plot")
ref = report(os.path.join(d, "pool", "calibration.json"))
answer = lambda r: [(q["value"], q["stderr"]) for q in r["parameters"]]  # noqa: E731

def mpi(n):
    return [mpirun, "--allow-run-as-root", "--oversubscribe", "-n", str(n), HCA, "calibrate", cal, "-q", "--no-plot"]


db = os.path.join(d, "mpi", "study.sqlite")
p = subprocess.run(mpi(2) + ["--db", db], capture_output=True, text=True, env=MPI_ENV, timeout=120)
expect(p.returncode == 0, "mpirun -n 2 hca calibrate finishes", p)
if p.returncode == 0:
    r = report(os.path.join(d, "mpi", "calibration.json"))
    expect(answer(r) == answer(ref), "the same parameters and standard errors as the thread pool (bitwise)")
    workers = {w for (w,) in __import__("sqlite3").connect(db).execute("SELECT DISTINCT worker FROM runs")}
    expect(workers and all("/rank " in w and "/rank 0" not in w for w in workers),
           f"the runs ran on the worker ranks ({sorted(workers)})")

db = os.path.join(d, "killed", "study.sqlite")
rc, err, at_kill, pid = kill_when(mpi(3) + ["--db", db], db, 8, target=lambda: rank_pid(db, 1), env=MPI_ENV)
expect(pid is not None and rc != 0, f"worker rank 1 killed (pid {pid}): mpirun ends the job (rc {rc})")
expect(len(at_kill) >= 8, f"{len(at_kill)} runs stored when the job ended")
p = hca("calibrate", cal, "--db", db, "-q", "--no-plot", check=False)
expect(p.returncode == 0, "the calibration resumes on the thread pool", p)
after = finished_runs(db)
expect(all(after.get(k) == v for k, v in at_kill.items()), "the resume reran none of the stored runs")
r = report(os.path.join(d, "killed", "calibration.json"))
expect(answer(r) == answer(ref), "and gives the same answer")
finish()
