"""`mpirun -n 2 hca sweep` gives the same results table as the local pool, and two Slurm-style
shards merged with `hca merge` equal the unsharded run (exact equality). The MPI part is skipped
(exit 77 at the end) when mpirun is absent."""
import os
import shutil
import sys

import sweeptest as T

work = T.workdir("mpi")
study = T.write_study(os.path.join(work, "m.toml"), T.GRID.format(name="mpi", reps=2))
local = os.path.join(work, "local.sqlite")
T.hca("sweep", study, "--db", local, "--jobs", "2")
ref = T.results(local)

# Shards: explicit --shard, and from the Slurm environment (0-based ids with TASK_MIN = 0).
s0, s1 = os.path.join(work, "s0.sqlite"), os.path.join(work, "s1.sqlite")
T.hca("sweep", study, "--db", s0, "--shard", "0/2")
env = dict(os.environ, SLURM_ARRAY_TASK_ID="2", SLURM_ARRAY_TASK_MIN="1", SLURM_ARRAY_TASK_COUNT="2")
r = T.hca("sweep", study, "--db", s1, env=env)
assert "shard 1/2" in r.stderr, r.stderr
n0 = T.query(s0, "SELECT COUNT(*) FROM runs WHERE status = 'ok'")[0][0]
n1 = T.query(s1, "SELECT COUNT(*) FROM runs WHERE status = 'ok'")[0][0]
# A run's shard is its run id (hex) mod n, whatever its position in the design.
want = [sum(1 for r in ref if int(r["run_id"], 16) % 2 == i) for i in (0, 1)]
assert [n0, n1] == want and n0 + n1 == 8, (n0, n1, want)
merged = os.path.join(work, "merged.sqlite")
T.hca("merge", merged, s0, s1)
T.same_table(T.results(merged), ref, "two shards merged vs unsharded")
assert T.query(merged, "PRAGMA integrity_check")[0][0] == "ok"

mpirun = shutil.which("mpirun")
if not mpirun:
    print("mpirun not found: MPI part skipped")
    sys.exit(77)
mdb = os.path.join(work, "mpi.sqlite")
env = dict(os.environ, OMPI_MCA_btl_vader_single_copy_mechanism="none", OMPI_MCA_rmaps_base_oversubscribe="1")
import subprocess
p = subprocess.run([mpirun, "--allow-run-as-root", "--oversubscribe", "-n", "2", T.HCA, "sweep", study,
                    "--db", mdb], capture_output=True, text=True, env=env, timeout=100)
if p.returncode != 0:
    sys.exit(f"FAIL: mpirun exited {p.returncode}\n{p.stdout}\n{p.stderr}")
assert "MPI task farm, 1 worker rank(s)" in p.stderr, p.stderr
workers = {w for (w,) in T.query(mdb, "SELECT DISTINCT worker FROM runs")}
assert all("/rank 1" in w for w in workers), workers
T.same_table(T.results(mdb), ref, "mpirun -n 2 vs local pool")
