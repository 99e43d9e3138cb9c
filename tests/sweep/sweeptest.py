"""Helpers of the sweep integration tests (driven by ctest; see CMakeLists.txt)."""
import os
import shutil
import sqlite3
import subprocess
import sys
import tempfile

HCA = os.environ.get("HCA_BIN", "hca")
DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data")
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))  # the checkout
# Outcomes that measure the machine, not the physics: excluded when tables are compared.
NONDETERMINISTIC = {"wall_s", "element_steps_per_s"}


def hca(*args, check=True, env=None, cwd=None):
    p = subprocess.run([HCA, *args], capture_output=True, text=True, env=env, cwd=cwd)
    if check and p.returncode != 0:
        sys.exit(f"hca {' '.join(args)} exited {p.returncode}:\n{p.stdout}\n{p.stderr}")
    return p


def workdir(name, area="sweep"):
    d = os.path.join(tempfile.gettempdir(), f"hca-{area}-test-{name}-{os.getpid()}")
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    return d


def write_study(path, body, base="tiny-scene.toml", copy_base=False):
    """A study file at `path` whose base scene is tests/sweep/data/`base`; with copy_base, a copy of
    that scene beside the study, so that the study reads nothing from the checkout (for a user who
    cannot read it, as in a clone inside a mode-0700 folder)."""
    base_path = os.path.join(DATA, base)
    if copy_base:
        base_path = shutil.copy(base_path, os.path.join(os.path.dirname(os.path.abspath(path)), base))
    with open(path, "w") as f:
        f.write(f'base = "{base_path}"\n' + body)
    return path


def results(db):
    """The results view as a list of dicts, machine-dependent columns removed."""
    con = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
    cur = con.execute("SELECT * FROM results ORDER BY point")
    cols = [c[0] for c in cur.description]
    rows = [{k: v for k, v in zip(cols, r) if k not in NONDETERMINISTIC} for r in cur]
    con.close()
    return rows


def query(db, sql, args=()):
    con = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
    r = con.execute(sql, args).fetchall()
    con.close()
    return r


def same_table(a, b, what):
    if a != b:
        print(f"FAIL: {what}: tables differ ({len(a)} vs {len(b)} rows)")
        for x, y in zip(a, b):
            if x != y:
                print(" first differing row:\n  ", x, "\n  ", y)
                break
        sys.exit(1)
    print(f"ok: {what} ({len(a)} rows, exact equality)")


GRID = """
[study]
name = "{name}"
[[factor]]
kind = "grid"
key = "loading.strain_rate"
values = [60, 80, 100, 120]
[[factor]]
kind = "replicates"
n = {reps}
"""


# Checks that report and go on: a test calls expect() for each claim and exits 1 at its end if
# `failures` is not empty.
failures = []


def expect(cond, what, p=None):
    if cond:
        print(f"ok: {what}")
    else:
        failures.append(what)
        print(f"FAIL: {what}" + (f"\n  rc={p.returncode}\n  stdout: {p.stdout[:1500]}\n  stderr: {p.stderr[:900]}" if p else ""))
