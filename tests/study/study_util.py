"""Helpers of the study tests: checks, a reduced copy of a study file, sweep and read the store.

A reduced study keeps a study's base scene, variables and derived settings and replaces the levels
of some factors (`levels` maps a factor key to its new values), so a test runs fewer points of the
same physics.
"""
import json
import os
import shutil
import sqlite3
import subprocess
import sys
import tempfile
import time
import tomllib

HCA = os.environ.get("HCA_BIN", "hca")
ROOT = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))

failures = []


def check(ok, what):
    print(("ok:   " if ok else "FAIL: ") + what)
    if not ok:
        failures.append(what)
    return ok


def toml_value(v):
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, list):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{json.dumps(k)} = {toml_value(x)}" for k, x in v.items()) + " }"
    if isinstance(v, bool):
        return "true" if v else "false"
    return repr(float(v)) if isinstance(v, float) else str(v)


def reduced_study(src, path, name, levels=None, base_overrides=None):
    """Writes to `path` a copy of study `src` named `name` with the factor levels in `levels`."""
    levels = levels or {}
    with open(src, "rb") as f:
        q = tomllib.load(f)
    here = os.path.dirname(src)
    lines = []
    base = q["base"]
    tables = {}
    if isinstance(base, str):
        lines.append(f"base = {json.dumps(os.path.normpath(os.path.join(here, base)))}")
    else:
        lines += ["[base]", f"file = {json.dumps(os.path.normpath(os.path.join(here, base['file'])))}"]
        tables = {k: v for k, v in base.items() if isinstance(v, dict)}
    for t, kv in (base_overrides or {}).items():
        tables.setdefault(t, {}).update(kv)
    if tables and isinstance(base, str):
        sys.exit("reduced_study: base overrides need a [base] table in the study")
    for t, kv in tables.items():
        lines += ["", f"[base.{t}]"] + [f"{k} = {toml_value(v)}" for k, v in kv.items()]
    lines += ["", "[study]", f"name = {json.dumps(name)}", "series = false", "", "[variables]"]
    lines += [f"{k} = {json.dumps(v)}" for k, v in q.get("variables", {}).items()]
    for fac in q["factor"]:
        fac = dict(fac)
        if fac.get("key") in levels:
            for k in ("values", "logspace", "linspace"):
                fac.pop(k, None)
            fac["values"] = levels[fac["key"]]
        lines += ["", "[[factor]]"] + [f"{k} = {toml_value(v)}" for k, v in fac.items()]
    lines += ["", "[derive]"] + [f"{json.dumps(k)} = {json.dumps(v)}" for k, v in q.get("derive", {}).items()]
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def workdir(tag):
    work = os.path.join(tempfile.gettempdir(), f"hca-{tag}-{os.getpid()}")
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    return work


def run(args, cwd, what=None):
    t0 = time.monotonic()
    p = subprocess.run([HCA] + args, cwd=cwd, capture_output=True, text=True)
    wall = time.monotonic() - t0
    if p.returncode != 0:
        sys.exit(f"hca {' '.join(args)} exited {p.returncode}:\n{p.stdout[-3000:]}\n{p.stderr[-3000:]}")
    if what:
        print(f"{what}: {wall:.1f} s wall")
    return p


def rows(db, columns):
    """The results view's rows (status, then the named columns), ordered by point."""
    con = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
    cols = ", ".join(f'"{c}"' for c in columns)
    out = con.execute(f"SELECT status, message, {cols} FROM results ORDER BY point").fetchall()
    con.close()
    return out


def finish(work):
    if failures:
        print(f"{len(failures)} check(s) failed; data kept in {work}")
        sys.exit(1)
    shutil.rmtree(work, ignore_errors=True)
