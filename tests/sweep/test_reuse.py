"""`hca sweep --reuse STORE` (docs/sweep.md "Reusing runs"): a run that another study's store holds
with the same run id and the same resolved scene, ended in class finished or not_fitted, is copied
instead of computed, and the study's results equal those of a sweep that computed every run.

  * study B shares 4 of its 6 runs with study A: B --reuse A computes 2, and B's results view equals
    that of B swept from scratch (every deterministic column, exactly); the reused runs' records
    (wall time, worker) are A's;
  * the same runs with another output setting (output.series_every, left out of the run id) are not
    reused: the run ids are equal but the resolved scenes differ;
  * a run of class failed in A is computed again;
  * a study that keeps no series reuses A's runs without copying their series; a study that keeps
    series does not reuse from a store that kept none;
  * a missing store, the sweep's own store and --reuse with --force are refused with exit 2, and the
    missing store's refusal writes nothing.
"""
import os
import shutil
import sys

import sweeptest as T

work = T.workdir("reuse")
GRID = """
[study]
name = "{name}"
{extra}
[[factor]]
kind = "grid"
key = "loading.strain_rate"
values = {rates}
[[factor]]
kind = "replicates"
n = 2
{factor}
"""
fails = []


def check(ok, what):
    print(("ok:   " if ok else "FAIL: ") + what)
    if not ok:
        fails.append(what)
    return ok


def study(name, rates, extra="", factor=""):
    return T.write_study(os.path.join(work, f"{name}.toml"),
                         GRID.format(name=name, rates=rates, extra=extra, factor=factor))


def sweep(st, db, *more, check_rc=True):
    return T.hca("sweep", st, "--db", db, "--jobs", "2", *more, check=check_rc)


def said(p, text):
    return text in p.stderr


def runs(db):
    return {r[0]: r[1:] for r in T.query(db, "SELECT run_id, status, wall_s, worker FROM runs")}


A = os.path.join(work, "a", "study.sqlite")
sweep(study("a", "[60, 80, 100, 120]"), A)

# B: 4 of its 6 runs are A's (rates 80 and 100); 140 is new.
B, REF = os.path.join(work, "b", "study.sqlite"), os.path.join(work, "ref", "study.sqlite")
sb = study("b", "[80, 100, 140]")
p = sweep(sb, B, "--reuse", A)
check(said(p, "reused 4 runs from") and said(p, "2 to run, 4 already done"),
      "B --reuse A: 4 runs reused, 2 computed")
sweep(sb, REF)
T.same_table(T.results(B), T.results(REF), "B with reuse against B computed from scratch")
ra, rb = runs(A), runs(B)
shared = [k for k in rb if k in ra]
check(len(shared) == 4 and all(rb[k] == ra[k] for k in shared),
      "the 4 reused runs keep A's records (status, wall time, worker)")
na = T.query(A, "SELECT count(*) FROM series WHERE run_id IN (%s)" % ",".join("?" * len(shared)), shared)[0][0]
nb = T.query(B, "SELECT count(*) FROM series WHERE run_id IN (%s)" % ",".join("?" * len(shared)), shared)[0][0]
check(na > 0 and na == nb, f"their series are copied ({nb} rows, A has {na})")

# C: B's design with another series cadence: equal run ids, different resolved scenes.
C = os.path.join(work, "c", "study.sqlite")
sc = study("c", "[80, 100, 140]", factor='[[factor]]\nkind = "grid"\nkey = "output.series_every"\nvalues = [7]\n')
p = sweep(sc, C, "--reuse", A)
ids_c = {r[0] for r in T.query(C, "SELECT run_id FROM runs")}
check(set(shared) <= ids_c, "C's runs have B's run ids (output.* is not hashed)")
check(said(p, "reused 0 runs from") and said(p, "6 to run, 0 already done"),
      "C --reuse A: nothing reused (the resolved scene differs in output.series_every)")

# A failed run in the source is computed again.
A2 = os.path.join(work, "a2", "study.sqlite")
os.makedirs(os.path.dirname(A2))
shutil.copy(A, A2)
bad = shared[0]
con = __import__("sqlite3").connect(A2)
con.execute("UPDATE runs SET status = 'unstable', status_class = 'failed' WHERE run_id = ?", (bad,))
con.commit()
con.close()
D = os.path.join(work, "d", "study.sqlite")
p = sweep(sb, D, "--reuse", A2)
check(said(p, "reused 3 runs from") and T.query(D, "SELECT status FROM runs WHERE run_id = ?", (bad,))[0][0] == "ok",
      "a run of class failed in the source is computed again (3 reused)")

# Series: a study without series reuses, without copying them; one with series does not reuse
# from a store without them.
E = os.path.join(work, "e", "study.sqlite")
se = study("e", "[80, 100, 140]", extra="series = false")
p = sweep(se, E, "--reuse", A)
check(said(p, "reused 4 runs from") and T.query(E, "SELECT count(*) FROM series")[0][0] == 0,
      "a study with series = false reuses 4 runs and stores no series")
F = os.path.join(work, "f", "study.sqlite")
p = sweep(study("f", "[80, 100]"), F, "--reuse", E)
check(said(p, "reused 0 runs from"), "a study that keeps series reuses nothing from a store that kept none")

# Refusals.
G = os.path.join(work, "g", "study.sqlite")
p = sweep(sb, G, "--reuse", os.path.join(work, "nope.sqlite"), check_rc=False)
check(p.returncode == 2 and "no such results store" in p.stderr and "--reuse" in p.stderr
      and not os.path.exists(G), f"a missing store: exit {p.returncode}, named, nothing written: {p.stderr.strip()[-160:]}")
p = sweep(sb, B, "--reuse", B, check_rc=False)
check(p.returncode == 2 and "own store" in p.stderr, f"the sweep's own store: exit {p.returncode}: {p.stderr.strip()[-120:]}")
p = sweep(sb, B, "--reuse", A, "--force", check_rc=False)
check(p.returncode == 2 and "--force" in p.stderr, f"--reuse with --force: exit {p.returncode}")

if fails:
    sys.exit(f"{len(fails)} check(s) failed")
shutil.rmtree(work, ignore_errors=True)
print("all reuse checks passed")
