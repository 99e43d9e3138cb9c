"""Profiles in the store: a sweep of the shear scene stores each finished run's probe profiles
(pore pressure and mean stress averaged over each row, against y) in the `profiles` table, at
the requested strains, at the peak, at the start of stage 2 and at 0.96 of the peak strain, so that Fig. 5b/6-type figures can be drawn from the store
alone; merged shards keep them."""
import os

import sweeptest as T

work = T.workdir("profiles")
study = T.write_study(os.path.join(work, "p.toml"), """
[study]
name = "profiles"
[[factor]]
kind = "grid"
key = "loading.normal_stress"
values = [10e6, 30e6]
""", base="tiny-shear.toml")
db = os.path.join(work, "res", "study.sqlite")
T.hca("sweep", study, "--db", db, "-q")
runs = T.query(db, "SELECT run_id, status FROM runs ORDER BY run_id")
assert len(runs) == 2 and all(s == "ok" for _, s in runs), runs
rows = T.query(db, "SELECT run_id, label, COUNT(*), MIN(coordinate), MAX(coordinate), "
                   "MIN(position), MAX(position) FROM profiles GROUP BY run_id, label ORDER BY run_id, label")
labels = sorted({r[1] for r in rows})
# the shear kind's own profiles too: the start of stage 2 and 0.96 of the peak strain
assert labels == ["peak", "pre_peak", "stage2_start", "strain_0.001", "strain_0.002"], labels
for run_id, label, n, c0, c1, y0, y1 in rows:
    assert n == 23 and c0 == c1 == "y_m", (label, n, c0)  # one value per row, against y
    assert 0 <= y0 < y1 <= 0.01
# the layer's pore pressure at the peak differs from the blocks' (dilatancy, k = 0)
for run_id, _ in runs:
    p = [v for (v,) in T.query(db, "SELECT pore_pressure FROM profiles WHERE run_id = ? AND label = 'peak' "
                                   "ORDER BY idx", (run_id,))]
    assert len(p) == 23 and min(p) < max(p), p
# merged shards keep the profiles
shards = []
for i in range(2):
    s = os.path.join(work, f"shard-{i}.sqlite")
    T.hca("sweep", study, "--db", s, "--shard", f"{i}/2", "-q")
    shards.append(s)
merged = os.path.join(work, "merged.sqlite")
T.hca("merge", merged, *shards)
n_db = T.query(db, "SELECT COUNT(*) FROM profiles")[0][0]
n_merged = T.query(merged, "SELECT COUNT(*) FROM profiles")[0][0]
assert n_db == n_merged > 0, (n_db, n_merged)
print("ok:", n_db, "profile rows stored and merged")
