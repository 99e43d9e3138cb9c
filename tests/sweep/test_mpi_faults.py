"""Faults in distributed sweeps (docs/sweep.md "When a rank or a shard dies"): what a user loses
when a worker rank of `mpirun -n 3 hca sweep` or one Slurm-style shard is killed mid-run, and that
a resume or merge then gives the results table of a clean run, nothing lost or duplicated.

* A worker rank SIGKILLed once 8 runs are stored: mpirun ends the whole job (non-zero exit); the
  store keeps every run finished before the kill; `hca sweep` resumes (on any executor) and reruns
  none of them; the results table equals the local pool's.
* Shard 1 of 2 SIGKILLed once 4 of its runs are stored: its store keeps them; the same shard
  command resumes it; `hca merge` of both shards equals the unsharded table.
The MPI part is skipped (exit 77 at the end) when mpirun is absent.
"""
import os
import shutil
import sys

import sweeptest as T
from mpi_faults import MPI_ENV, finished_runs, kill_when, rank_pid

work = T.workdir("mpi-faults")
study = T.write_study(os.path.join(work, "f.toml"), T.GRID.format(name="faults", reps=12))  # 48 runs
local = os.path.join(work, "local.sqlite")
T.hca("sweep", study, "--db", local, "--jobs", "2", "-q")
ref = T.results(local)

# A shard killed mid-run, resumed, merged.
s0, s1 = os.path.join(work, "s0.sqlite"), os.path.join(work, "s1.sqlite")
T.hca("sweep", study, "--db", s0, "--shard", "0/2", "-q")
rc, err, at_kill, _ = kill_when([T.HCA, "sweep", study, "--db", s1, "--shard", "1/2", "-q"], s1, 4)
T.expect(rc == -9 and len(at_kill) >= 4, f"shard 1/2 killed with {len(at_kill)} runs stored (rc {rc})")
T.hca("sweep", study, "--db", s1, "--shard", "1/2", "-q")
after = finished_runs(s1)
T.expect(all(after.get(k) == v for k, v in at_kill.items()), "the resumed shard reran none of its stored runs")
merged = os.path.join(work, "merged.sqlite")
T.hca("merge", merged, s0, s1)
T.same_table(T.results(merged), ref, "a killed and resumed shard, merged, vs unsharded")

mpirun = shutil.which("mpirun")
if not mpirun:
    print("mpirun not found: MPI part skipped")
    sys.exit(1 if T.failures else 77)
mdb = os.path.join(work, "mpi.sqlite")
cmd = [mpirun, "--allow-run-as-root", "--oversubscribe", "-n", "3", T.HCA, "sweep", study, "--db", mdb]
rc, err, at_kill, pid = kill_when(cmd, mdb, 8, target=lambda: rank_pid(mdb, 1), env=MPI_ENV)
print(err[-400:])
T.expect(pid is not None and rc != 0, f"worker rank 1 killed (pid {pid}): mpirun ends the job (rc {rc})")
T.expect(len(at_kill) >= 8, f"{len(at_kill)} runs stored when the job ended")
left = T.query(mdb, "SELECT status, COUNT(*) FROM runs GROUP BY status")
print(f"  the store after the kill: {left}")
p = T.hca("sweep", study, "--db", mdb, "--jobs", "2", check=False)
T.expect(p.returncode == 0, "the sweep resumes after the killed job", p)
after = finished_runs(mdb)
T.expect(all(after.get(k) == v for k, v in at_kill.items()), "the resume reran none of the runs stored before the kill")
T.same_table(T.results(mdb), ref, "killed worker rank + resume vs local pool")
if T.failures:
    sys.exit(f"{len(T.failures)} check(s) failed")
print("all checks passed")
