"""A study that grows: adding a level or a factor keeps every stored run whose run id is still in
the design and runs only the new ones (`--dry-run` says which are new); a design that drops stored
runs is refused (exit 2). Shards are decided by run id, so growing a study keeps each run in its
shard, and `hca merge` accepts shards of the grown design into a store of the smaller one."""
import os
import sys

import sweeptest as T

work = T.workdir("grow")
failures = T.failures
expect = T.expect


def study(name, rates, reps):
    body = T.GRID.format(name="grow", reps=reps).replace("values = [60, 80, 100, 120]", f"values = {rates}")
    return T.write_study(os.path.join(work, name + ".toml"), body)


small, more, wider, fewer = (study("small", [60, 80], 1), study("more", [60, 80, 100], 1),
                             study("wider", [60, 80, 100], 2), study("fewer", [60], 1))
db = os.path.join(work, "grow.sqlite")
T.hca("sweep", small, "--db", db, "-q")
first = dict(T.query(db, "SELECT run_id, finished_at || session FROM runs"))
expect(len(first) == 2, "2 runs of the small design")

# One more level: the dry run names the new run; the sweep keeps the stored ones.
p = T.hca("sweep", more, "--db", db, "--dry-run", check=False)
new_lines = [l for l in p.stdout.splitlines() if not l.startswith("#") and l.split()[2] == "new"]
expect(p.returncode == 0 and "the study grew: 1 new run, 2 stored runs kept" in p.stdout and len(new_lines) == 1
       and "loading.strain_rate=100" in new_lines[0] and "# would run 1 of 3" in p.stdout, "dry run of a grown study", p)
p = T.hca("sweep", more, "--db", db, check=False)
after = dict(T.query(db, "SELECT run_id, finished_at || session FROM runs"))
expect(p.returncode == 0 and "the study grew" in p.stderr and "1 to run, 2 already done" in p.stderr
       and all(after[k] == v for k, v in first.items()) and len(after) == 3, "a grown study runs only the new run", p)

# A new factor (replicates): scene.seed = 1 is the default, so the old runs are still in the design.
p = T.hca("sweep", wider, "--db", db, check=False)
expect(p.returncode == 0 and "3 to run, 3 already done" in p.stderr, "a new factor keeps the stored runs", p)
ref_db = os.path.join(work, "ref.sqlite")
T.hca("sweep", wider, "--db", ref_db, "-q")
T.same_table(T.results(db), T.results(ref_db), "grown store vs the grown design swept at once")

# Dropping stored runs is refused, and nothing changes.
p = T.hca("sweep", fewer, "--db", db, check=False)
expect(p.returncode == 2 and "5 stored runs are not in the new design" in p.stderr
       and len(T.query(db, "SELECT run_id FROM runs")) == 6, "a design that drops runs is refused", p)

# Shards by run id: each run's shard is int(run_id, 16) mod n, in both designs.
def shard_map(path, n):
    m = {}
    for i in range(n):
        p = T.hca("sweep", path, "--db", os.path.join(work, "none.sqlite"), "--dry-run", "--shard", f"{i}/{n}")
        for l in p.stdout.splitlines():
            if not l.startswith("#") and "(other shard)" not in l:
                m[l.split()[1]] = i
    return m


small_map, wide_map = shard_map(small, 3), shard_map(wider, 3)
expect(all(wide_map[k] == v for k, v in small_map.items()) and all(int(k, 16) % 3 == v for k, v in wide_map.items())
       and len(wide_map) == 6, "shards are assigned by run id and survive growth")

# Shards of the small design merged, then shards of the grown design merged into the same store.
merged = os.path.join(work, "merged.sqlite")
shards = [os.path.join(work, f"s{i}.sqlite") for i in range(2)]
for i, s in enumerate(shards):
    T.hca("sweep", small, "--db", s, "--shard", f"{i}/2", "-q")
T.hca("merge", merged, *shards)
for i, s in enumerate(shards):
    T.hca("sweep", wider, "--db", s, "--shard", f"{i}/2", "-q")
p = T.hca("merge", merged, *shards, check=False)
expect(p.returncode == 0, "merge accepts shards of the grown design", p)
if p.returncode == 0:
    T.same_table(T.results(merged), T.results(ref_db), "merged shards of the grown design vs unsharded")
other = T.write_study(os.path.join(work, "other.toml"), T.GRID.format(name="grow", reps=1).replace(
    "values = [60, 80, 100, 120]", "values = [200]"))
odb = os.path.join(work, "other.sqlite")
T.hca("sweep", other, "--db", odb, "-q")
p = T.hca("merge", merged, odb, check=False)
expect(p.returncode != 0 and "neither holds all runs of the other" in p.stderr, "merge refuses another study", p)

if failures:
    sys.exit(f"{len(failures)} failed: {failures}")
