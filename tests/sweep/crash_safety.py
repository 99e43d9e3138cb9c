"""Crash safety, measured: a sweep SIGKILLed at K random moments (seeded), each kill followed by a
resume, and a merge SIGKILLed at K random moments.

Checks after every kill: PRAGMA integrity_check ok; no finished result lost (every run that was
`ok` is still `ok`, untouched: same session, same outcomes); none duplicated (one runs row per run
id, one results row per distinct run). At the end: the results table equal to an uninterrupted
run's (exact equality, machine-dependent columns excluded). A killed merge leaves OUT as it was or
fully merged, never in between. SIGINT and SIGTERM print how to resume and exit 130 / 143.

  /usr/bin/python3 tests/sweep/crash_safety.py [--kills 20] [--seed 13]   (HCA_BIN = the binary)
ctest runs a short variant (--kills 5)."""
import argparse
import hashlib
import os
import random
import signal
import sqlite3
import subprocess
import sys
import time

import sweeptest as T

ap = argparse.ArgumentParser()
ap.add_argument("--kills", type=int, default=20)
ap.add_argument("--seed", type=int, default=13)
ap.add_argument("--reps", type=int, default=30, help="replicates per rate (4 rates)")
args = ap.parse_args()
rng = random.Random(args.seed)
work = T.workdir("crash")
study = T.write_study(os.path.join(work, "c.toml"), T.GRID.format(name="crash", reps=args.reps))
ref = os.path.join(work, "ref.sqlite")
t0 = time.time()
T.hca("sweep", study, "--db", ref, "--jobs", "2", "-q")
t_ref = time.time() - t0
n_runs = T.query(ref, "SELECT COUNT(*) FROM runs")[0][0]
print(f"uninterrupted sweep: {n_runs} runs in {t_ref:.2f} s")
failures = []


def fail(what):
    failures.append(what)
    print("FAIL:", what)


def snapshot(db):
    """run_id -> (status, session, outcomes) of the finished runs; duplicate counts; integrity."""
    con = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
    integrity = con.execute("PRAGMA integrity_check").fetchall()
    ok = {}
    for rid, session in con.execute("SELECT run_id, session FROM runs WHERE status = 'ok'"):
        outs = tuple(con.execute("SELECT name, value FROM outcomes WHERE run_id = ? AND name NOT IN "
                                 "('wall_s', 'element_steps_per_s') ORDER BY name", (rid,)).fetchall())
        ok[rid] = (session, outs)
    dup_runs = con.execute("SELECT COUNT(*) - COUNT(DISTINCT run_id) FROM runs").fetchone()[0]
    dup_results = con.execute("SELECT COUNT(*) - COUNT(DISTINCT run_id) FROM results").fetchone()[0]
    con.close()
    return integrity, ok, dup_runs + dup_results


# ---- the sweep, killed K times ----
db = os.path.join(work, "killed", "study.sqlite")
seen = {}  # finished runs so far
kills = moments = 0
lost = dups = bad_integrity = 0
for k in range(args.kills):
    moment = rng.uniform(0.0, 0.8)
    p = subprocess.Popen([T.HCA, "sweep", study, "--db", db, "--jobs", "2", "-q"],
                         stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    time.sleep(moment)
    if p.poll() is not None:
        print(f"kill {k + 1}: the sweep ended before {moment:.3f} s (exit {p.returncode})")
        if p.returncode != 0:
            fail(f"sweep exited {p.returncode}: {p.stderr.read()[-300:]}")
        p.stderr.close()
        break
    p.send_signal(signal.SIGKILL)
    p.wait()
    p.stderr.close()
    kills += 1
    if not os.path.exists(db):
        print(f"kill {k + 1} at {moment:.3f} s: before the store was created")
        continue
    integrity, ok, d = snapshot(db)
    moments += 1
    gone = [r for r in seen if ok.get(r) != seen[r]]
    lost += len(gone)
    dups += d
    if integrity != [("ok",)]:
        bad_integrity += 1
        fail(f"kill {k + 1}: integrity_check {integrity[:3]}")
    if gone:
        fail(f"kill {k + 1}: {len(gone)} finished runs lost or rewritten")
    if d:
        fail(f"kill {k + 1}: {d} duplicated rows")
    print(f"kill {k + 1} at {moment:.3f} s: {len(ok)} of {n_runs} runs finished, integrity {integrity[0][0]}")
    seen = ok
r = T.hca("sweep", study, "--db", db, "--jobs", "2", check=False)
if r.returncode != 0:
    fail(f"final resume exited {r.returncode}: {r.stderr[-300:]}")
integrity, ok, d = snapshot(db)
lost += len([x for x in seen if ok.get(x) != seen[x]])
dups += d
T.same_table(T.results(db), T.results(ref), f"sweep killed {kills} times + resumed vs uninterrupted")
print(f"SWEEP: {kills} SIGKILLs, {moments} with a store to check; finished results lost or rewritten: {lost}; "
      f"duplicated: {dups}; integrity failures: {bad_integrity}; final integrity {integrity[0][0]}")

# ---- SIGINT and SIGTERM: a message saying how to resume ----
for sig, code in ((signal.SIGINT, 130), (signal.SIGTERM, 143)):
    sdb = os.path.join(work, f"sig{code}", "study.sqlite")
    p = subprocess.Popen([T.HCA, "sweep", study, "--db", sdb, "--jobs", "1", "-q"], stdout=subprocess.DEVNULL,
                         stderr=subprocess.PIPE, text=True)
    t1 = time.time()
    while time.time() - t1 < 30 and p.poll() is None:
        time.sleep(0.02)
        try:
            if T.query(sdb, "SELECT COUNT(*) FROM runs WHERE status = 'ok'")[0][0] >= 3:
                break
        except sqlite3.Error:
            pass
    p.send_signal(sig)
    err = p.stderr.read()
    p.wait()
    want = f"hca sweep {study} --db {sdb}"
    if p.returncode != code or "interrupted" not in err or want not in err:
        fail(f"{sig.name}: exit {p.returncode} (want {code}), message {err[-300:]!r}")
    else:
        print(f"ok: {sig.name}: exit {code}: {err.strip().splitlines()[0]} / {err.strip().splitlines()[-1].strip()}")
    r = T.hca("sweep", study, "--db", sdb, "--jobs", "2", "-q", check=False)
    if r.returncode != 0 or T.results(sdb) != T.results(ref):
        fail(f"{sig.name}: resume did not complete to the uninterrupted table")

# ---- the merge, killed K times ----
shards = [os.path.join(work, f"shard{i}.sqlite") for i in range(4)]
for i, s in enumerate(shards):
    T.hca("sweep", study, "--shard", f"{i}/4", "--db", s, "--jobs", "2", "-q")
out = os.path.join(work, "merged.sqlite")


def digest(path):
    return hashlib.sha256(open(path, "rb").read()).hexdigest()


T.hca("merge", out, shards[0])
before = digest(out)
t1 = time.time()
T.hca("merge", os.path.join(work, "timing.sqlite"), shards[0], *shards[1:])
t_merge = time.time() - t1
full = T.results(os.path.join(work, "timing.sqlite"))
print(f"uninterrupted merge of 4 shards: {t_merge:.3f} s")
m_kills = unchanged = complete = 0
for k in range(args.kills):
    moment = rng.uniform(0.0, t_merge)
    p = subprocess.Popen([T.HCA, "merge", out, *shards[1:]], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    time.sleep(moment)
    if p.poll() is None:
        p.send_signal(signal.SIGKILL)
        p.wait()
        m_kills += 1
    if T.query(out, "PRAGMA integrity_check")[0][0] != "ok":
        fail(f"merge kill {k + 1}: integrity")
    if digest(out) == before:
        unchanged += 1
    elif T.results(out) == full:
        complete += 1
        # start again from the one-shard OUT, so that every try has a merge to interrupt
        T.hca("merge", os.path.join(work, "reset.sqlite"), shards[0])
        os.replace(os.path.join(work, "reset.sqlite"), out)
        before = digest(out)
    else:
        fail(f"merge kill {k + 1} at {moment:.3f} s: OUT neither unchanged nor fully merged")
T.hca("merge", out, *shards[1:])
T.same_table(T.results(out), T.results(ref), "merge after killed merges vs uninterrupted sweep")
print(f"MERGE: {args.kills} tries, {m_kills} SIGKILLs mid-merge; OUT unchanged after {unchanged}, fully merged "
      f"after {complete}, in between after {args.kills - unchanged - complete}")
if failures:
    sys.exit(f"FAIL: {len(failures)} problem(s)")
print("ok: crash safety")
