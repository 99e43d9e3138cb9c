"""Every subcommand behaves like its neighbours: --version, bare `hca`, usage errors exit 2 with the
command's usage, bad values (--jobs 0/-1/many) are refused, `--set 'key = value'` and integral
numbers for integer keys are accepted, a scene given to `hca sweep` is named as a scene, a zero-byte
store and a CSV with a BOM or a duplicated header get clear messages, `fit --json -` writes JSON only."""
import json
import os
import sqlite3
import sys

import sweeptest as T

work = T.workdir("cli")
failures = T.failures
expect = T.expect


scene = os.path.join(T.DATA, "tiny-scene.toml")

p = T.hca("--version", check=False)
expect(p.returncode == 0 and p.stdout.startswith("hca ") and "model hca-model-" in p.stdout, "--version", p)

p = T.hca(check=False)
expect(p.returncode == 0 and all(c in p.stdout for c in ("run", "sweep", "runs", "show", "export", "fit")),
       "bare hca lists the subcommands", p)

# Usage errors: exit 2, a message, and the usage of the command concerned.
for args, msg, usage in [
    (["frobnicate"], "unknown command 'frobnicate'", "Subcommands:"),
    (["sweep"], "study is required", "Usage: hca sweep"),
    (["run", scene, "--no-such-option"], "--no-such-option", "Usage: hca run"),
    (["sweep", scene, "--jobs", "many"], "many", "Usage: hca sweep"),
    (["sweep", scene, "--jobs", "0"], "0 is not allowed", "Usage: hca sweep"),
    (["sweep", scene, "--jobs", "-1"], "-1 is not allowed", "Usage: hca sweep"),
    (["status"], "required", "Usage: hca status"),
    (["show"], "run is required", "Usage: hca show"),
]:
    p = T.hca(*args, check=False, cwd=work)
    expect(p.returncode == 2 and msg in p.stderr and usage in p.stderr, f"usage error {' '.join(args[:1] + args[2:])}", p)

# --set with spaces; integral numbers for integer keys (command line and scene file).
out = os.path.join(work, "run1")
p = T.hca("run", scene, "--set", "run.max_steps = 1e2", "--set", " scene.seed= 2.0 ", "--out", out, check=False)
summary = json.load(open(os.path.join(out, "summary.json"))) if p.returncode == 0 else {}
expect(p.returncode == 0 and summary["scene"]["run.max_steps"] == 100 and summary["scene"]["scene.seed"] == 2,
       "--set 'key = value' and integral numbers as integers", p)
p = T.hca("run", scene, "--set", "run.max_steps=1.5", "--out", out, check=False)
expect(p.returncode == 2 and "run.max_steps = 1.5" in p.stderr and "not integral" in p.stderr, "1.5 refused for an integer key", p)
float_scene = os.path.join(work, "float-seed.toml")
with open(float_scene, "w") as f:
    f.write(open(scene).read() + "\n[scene]\nseed = 3.0\n[run]\nmax_steps = 1e2\n")
p = T.hca("run", float_scene, "--out", out, check=False)
expect(p.returncode == 0 and json.load(open(os.path.join(out, "summary.json")))["scene"]["scene.seed"] == 3,
       "scene.seed = 3.0 in a scene file", p)

# A scene given to `hca sweep`.
p = T.hca("sweep", scene, check=False, cwd=work)
expect(p.returncode == 2 and "this is a scene file" in p.stderr and "hca run" in p.stderr, "sweep SCENE.toml", p)

# `hca params` shows each key's default and meaning.
p = T.hca("params", check=False)
expect(p.returncode == 0 and "default 0.01" in p.stdout.split("sample.width", 1)[1].split("\n\n")[0]
       if "sample.width" in p.stdout else False, "params shows defaults", p)

# A zero-byte store, and a file that is no SQLite database.
empty = os.path.join(work, "empty.sqlite")
open(empty, "w").close()
p = T.hca("export", empty, check=False)
expect(p.returncode == 2 and "empty file (0 bytes)" in p.stderr and "hca sweep" in p.stderr, "zero-byte store (export)", p)
p = T.hca("runs", empty, check=False)
expect(p.returncode == 2 and "empty file (0 bytes)" in p.stderr, "zero-byte store (runs)", p)
junk = os.path.join(work, "junk.sqlite")
open(junk, "w").write("not a database at all, just some text that is long enough to be read\n" * 20)
p = T.hca("export", junk, check=False)
expect(p.returncode == 2 and "not a results store" in p.stderr, "non-SQLite store", p)

# A point CSV with a UTF-8 BOM is read; a duplicated header column is refused with its place.
def points_study(name, csv_text):
    csv = os.path.join(work, name + ".csv")
    open(csv, "w", encoding="utf-8").write(csv_text)
    return T.write_study(os.path.join(work, name + ".toml"),
                         f'[study]\nname = "{name}"\n[[factor]]\nkind = "points"\ncsv = "{csv}"\n')


p = T.hca("sweep", points_study("bom", "\ufeffloading.strain_rate\n60\n80\n"), "--dry-run", check=False, cwd=work)
expect(p.returncode == 0 and "2 points" in p.stdout, "point CSV with a UTF-8 BOM", p)
p = T.hca("sweep", points_study("dup", "loading.strain_rate,loading.strain_rate\n60,70\n"), "--dry-run",
          check=False, cwd=work)
expect(p.returncode == 2 and "dup.csv:1:" in p.stderr and "twice" in p.stderr, "point CSV with a duplicated header", p)

# fit --data: BOM accepted, duplicated column refused; --json - writes JSON only on stdout.
rows = "\n".join(f"{a:.6g},{62e6 + 8e6 / (1 + (a / 1e7) ** -1.8):.9g}" for a in
                 [10 ** (4 + 0.5 * i) for i in range(13)])
data = os.path.join(work, "fit.csv")
open(data, "w", encoding="utf-8").write("\ufeffa_fluid_Pa,strength_Pa\n" + rows + "\n")
p = T.hca("fit", "--data", data, "--law", "logistic", "--json", "-", check=False)
try:
    j = json.loads(p.stdout)
    only_json = j.get("law") == "logistic"
except ValueError:
    only_json = False
expect(p.returncode == 0 and only_json, "fit --json - writes only JSON to stdout (BOM CSV read)", p)
dup = os.path.join(work, "dup-fit.csv")
open(dup, "w").write("a_fluid_Pa,strength_Pa,strength_Pa\n1e5,6e7,6e7\n")
p = T.hca("fit", "--data", dup, "--law", "logistic", check=False)
expect(p.returncode == 2 and "dup-fit.csv:1" in p.stderr and "twice" in p.stderr, "fit CSV with a duplicated column", p)

# a fluid-only key swept on a dry base: a warning naming the key and where it is set (it has no
# effect), before the runs; `hca run` refuses it outright (cli_bad_input)
dry = T.write_study(os.path.join(work, "dry-k.toml"), """
[study]
name = "dry-k"
[[factor]]
kind = "grid"
key = "solid.permeability"
values = [1e-15, 1e-14]
""")
p = T.hca("sweep", dry, "--dry-run", check=False)
expect(p.returncode == 0 and "warning" in p.stderr and "solid.permeability" in p.stderr
       and "dry" in p.stderr and "dry-k.toml:" in p.stderr,
       "a fluid-only key on a dry base is warned about, with its location", p)

if failures:
    sys.exit(f"{len(failures)} failed: {failures}")
