"""The README's "Exit codes" table, command by command, and the messages it promises: a missing
store (exit 2, naming the store), bad input (2), a run that failed (`hca run`: 1; a sweep: 0, failed
runs are data), a run that ended at a limit (`hca run`: 0 and a note); a merge that fails leaves
no OUT.lock; stores of different study names are merged only with --force; one naming rule for
studies (explicit or the file's stem). Runs of the tiny scene only: a few seconds."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import sweeptest  # noqa: E402
from sweeptest import DATA, expect, hca, workdir, write_study  # noqa: E402

work = workdir("contract")
os.chdir(work)
TINY = os.path.join(DATA, "tiny-scene.toml")
TIMEOUT = os.path.join(DATA, "tiny-timeout-scene.toml")


def run(*args):
    return hca(*args, check=False, cwd=work)


# --- naming: an explicit name with a space and a non-ASCII letter is accepted (as from a stem)
NAME = "stüdy 1"
study = write_study(os.path.join(work, "s.toml"), f"""
[study]
name = "{NAME}"
[[factor]]
kind = "grid"
key = "loading.strain_rate"
values = [80, 100]
""")
store = os.path.join("results", NAME, "study.sqlite")

# --- no store: every reader exits 2 and names the store it looked for
for args in (["status", study], ["runs", study], ["export", study], ["show", "0123abcd", study],
             ["fit", study, "--law", "logistic"], ["plot", study, "--law", "logistic"], ["report", study],
             ["runs", "--db", "nowhere.sqlite"], ["export", "--db", "nowhere.sqlite"],
             ["fit", "--db", "nowhere.sqlite", "--law", "logistic"],
             ["plot", "--db", "nowhere.sqlite", "--law", "logistic"]):
    p = run(*args)
    want = store if study in args else "nowhere.sqlite"
    expect(p.returncode == 2 and want in p.stderr and "no such results store" in p.stderr,
           f"no store: hca {args[0]} exits 2 naming {want}", p)
p = run("merge", "m.sqlite", "nowhere.sqlite")
expect(p.returncode == 2 and "nowhere.sqlite" in p.stderr and not os.path.exists("m.sqlite.lock"),
       "no store: hca merge of a missing input exits 2", p)

# --- bad input: 2
for args, what in ((["run", TINY, "--set", "solid.nope=1"], "run: unknown key"),
                   (["params", "--nope"], "params: unknown option"),
                   (["sweep", os.path.join(DATA, "bad", "02-unknown-key.toml"), "--dry-run"], "sweep: unknown key"),
                   (["status", os.path.join(DATA, "bad", "01-syntax.toml")], "status: TOML syntax error"),
                   (["show", "zz"], "show: not a run id"),
                   (["fit", study, "--law", "nope"], "fit: unknown law"),
                   (["calibrate", "missing.toml"], "calibrate: missing file"),
                   (["run", TINY, "--out", TINY], "run --out at a regular file"),
                   (["export", "--db", "nowhere.sqlite", "--series", "0123abcd"], "export --series, no store")):
    p = run(*args)
    expect(p.returncode == 2, f"bad input: hca {what} exits 2", p)
p = run("run", TINY, "--out", TINY)
expect("--out = " + TINY in p.stderr and "not a folder" in p.stderr, "run --out at a file: the message", p)
# the unknown-law message lists every law the command accepts
p = run("fit", study, "--law", "nope")
expect(all(l in p.stderr for l in ("logistic", "shear", "collapse", "c_solid")), "fit: every law listed", p)
p = run("plot", study, "--law", "c_solid")
expect(p.returncode == 2 and "collapse" in p.stderr and "c_solid" not in p.stderr.split("allowed")[-1],
       "plot: its own laws listed", p)

# --- hca run: a failed run exits 1, a run ended at a limit 0 with a note
p = run("run", TIMEOUT, "--out", "r-timeout", "-q")
expect(p.returncode == 1 and "status timeout" in p.stdout and "largest stress (not a strength)" in p.stdout
       and "no pair broke" in p.stdout and "first failure n/a" not in p.stdout and "status timeout" in p.stderr,
       "hca run: timeout exits 1", p)
p = run("run", TINY, "--set", "run.max_strain=0.0005", "--out", "r-limit", "-q")
expect(p.returncode == 0 and "status max_strain" in p.stdout and "largest stress (not a strength)" in p.stdout
       and "note" in p.stderr, "hca run: max_strain exits 0 with a note", p)

# --- a sweep whose runs fail is done (0); its store then answers
failing = write_study(os.path.join(work, "failing.toml"), """
[[factor]]
kind = "grid"
key = "loading.strain_rate"
values = [80, 100]
""", base="tiny-timeout-scene.toml")
p = run("sweep", failing, "--jobs", "1", "-q")
expect(p.returncode == 0, "sweep of failing runs exits 0", p)
p = run("status", failing)
expect(p.returncode == 0 and "timeout" in p.stdout, "status of failed runs exits 0", p)

# --- the good study: sweep, readers 0; a base key swept by a factor gives one note
p = run("sweep", study, "--jobs", "2", "-q", "--dry-run")
expect(p.returncode == 0 and "2 distinct runs" in p.stdout, "dry run", p)
expect(p.stderr.count("loading.strain_rate = 100 is set in the base scene at " + TINY + ":10") == 1
       and f"{study}:5" in p.stderr, "dry run: one note for the base key the grid sweeps", p)
p = run("sweep", study, "--jobs", "2", "-q")
expect(p.returncode == 0 and p.stderr.count("set in the base scene") == 1 and os.path.exists(store),
       "sweep of 'stüdy 1' exits 0 (explicit name with a space and an umlaut)", p)
for args in (["status", study], ["runs", study], ["export", study], ["runs", "--db", store]):
    p = run(*args)
    expect(p.returncode == 0, f"hca {' '.join(args[:1])} exits 0", p)
one = write_study(os.path.join(work, "one.toml"), "")
p = run("sweep", one, "--dry-run")
expect(p.returncode == 0 and "1 point, 1 distinct run;" in p.stdout and "of 1 distinct run;" in p.stdout,
       "one point: singular", p)
p = run("export", study, "--out", os.path.join(TINY, "x.csv"))
expect(p.returncode == 2 and "--out" in p.stderr and "cannot be created" in p.stderr, "export --out under a file", p)

# --- merge: different study names refused (exit 1, both names, no lock, no OUT); --force merges
other = write_study(os.path.join(work, "other.toml"), """
[[factor]]
kind = "grid"
key = "loading.strain_rate"
values = [80, 100]
""")
run("sweep", other, "--jobs", "2", "-q")
other_store = os.path.join("results", "other", "study.sqlite")
p = run("merge", "merged.sqlite", store, other_store)
expect(p.returncode == 1 and f"'{NAME}'" in p.stderr and "'other'" in p.stderr and "--force" in p.stderr
       and not os.path.exists("merged.sqlite") and not os.path.exists("merged.sqlite.lock")
       and not os.path.exists("merged.sqlite.merging"), "merge of two study names refused, nothing left", p)
p = run("merge", "merged.sqlite", store, other_store, "--force")
expect(p.returncode == 0 and os.path.exists("merged.sqlite"), "merge --force of two study names", p)

# --- naming: '/' and 256 bytes refused with file, line, key, value and the rule
for name, why in (("a/b", "'/'"), ("x" * 256, "256 bytes")):
    bad = write_study(os.path.join(work, "bad.toml"), f'[study]\nname = "{name}"\n')
    p = run("sweep", bad, "--dry-run")
    expect(p.returncode == 2 and f"{bad}:3:" in p.stderr and f'study.name = "{name}"' in p.stderr and why in p.stderr
           and "valid file name" in p.stderr, f"study name {name[:8]}... refused", p)
if sweeptest.failures:
    sys.exit(f"{len(sweeptest.failures)} failed: {sweeptest.failures}")
print("ok: exit codes and messages as documented")
