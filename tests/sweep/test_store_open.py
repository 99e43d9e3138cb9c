"""Readers of a store (status, runs, export, fit, plot) check it and never write it:
* a store whose pages were overwritten is refused (exit 2, the file named, what quick_check found);
* a store in a read-only folder is read (mode=ro, immutable) without creating -wal/-shm files.
The read-only case runs the commands as the unprivileged user 65534 (setpriv): as root, file
permissions are not enforced, so chmod alone would test nothing. Without setpriv (or as non-root
already) it runs the commands directly. That user may not be able to read the checkout (a clone
inside a mode-0700 folder, as `mktemp -d` makes): everything the case reads is in the test's own
world-readable folder: the study and its base scene, the store, a copy of the hca binary and of the
scripts the readers run (HCA_SCRIPTS_DIR)."""
import os
import random
import shutil
import stat
import subprocess
import sys

import sweeptest as T

work = T.workdir("store-open")
os.chmod(work, 0o755)
study = T.write_study(os.path.join(work, "s.toml"), T.GRID.format(name="s", reps=3), copy_base=True)  # 12 runs
db = os.path.join(work, "results", "s", "study.sqlite")
T.hca("sweep", study, "--jobs", "2", "-q", cwd=work)
good_csv = T.hca("export", study, cwd=work).stdout
failures = 0


def expect(cond, what, p=None):
    global failures
    print(("ok: " if cond else "FAIL: ") + what)
    if not cond:
        failures += 1
        if p is not None:
            print(f"   exit {p.returncode}\n   stdout: {p.stdout[-400:]}\n   stderr: {p.stderr[-600:]}")


# (the tiny scene's strengths are beyond the quasi-static limit; the readers keep them here)
READERS = [("status", study), ("runs", study), ("export", study),
           ("fit", study, "--law", "dilatancy", "--x", "loading.strain_rate", "--include-outside-validity"),
           ("plot", study, "--law", "dilatancy", "--x", "loading.strain_rate", "--include-outside-validity",
            "--out", os.path.join(work, "out", "pl"))]
os.makedirs(os.path.join(work, "out"))
os.chmod(os.path.join(work, "out"), 0o777)  # the plot's own output: writable by the user of the read-only case

# ---- a damaged copy: 16 KB in the middle of the file overwritten with random bytes ----
shutil.copytree(os.path.join(work, "results"), os.path.join(work, "good"))
size = os.path.getsize(db)
rng = random.Random(13)
with open(db, "r+b") as f:
    f.seek(size // 2 // 4096 * 4096)
    f.write(bytes(rng.getrandbits(8) for _ in range(16384)))
for args in READERS:
    p = T.hca(*args, check=False, cwd=work)
    expect(p.returncode == 2 and "results/s/study.sqlite: the results store is damaged" in p.stderr in p.stderr and "quick_check found" in p.stderr
           and "Traceback" not in p.stderr, f"{args[0]} of a damaged store: exit 2, named, what was found", p)
p = T.hca("export", "--db", db, check=False)
expect(p.returncode == 2 and p.stdout == "" and "damaged" in p.stderr, "export --db of a damaged store writes no CSV", p)
print("   message:", p.stderr.strip()[:300])
p = T.hca("merge", os.path.join(work, "m.sqlite"), db, check=False)
expect(p.returncode == 2 and "damaged" in p.stderr and not os.path.exists(os.path.join(work, "m.sqlite")),
       "merge of a damaged input: exit 2, nothing written", p)
shutil.rmtree(os.path.join(work, "results"))
os.rename(os.path.join(work, "good"), os.path.join(work, "results"))

# ---- a read-only store ----
sdir = os.path.dirname(db)
for f in os.listdir(sdir):
    if f != "study.sqlite":
        os.remove(os.path.join(sdir, f))  # lock file, a fit's JSON: the folder holds the store alone
if os.path.exists(db + "-wal"):
    sys.exit("FAIL: set-up: the finished sweep left a -wal file")
os.chmod(db, 0o444)
os.chmod(sdir, 0o555)
os.chmod(os.path.dirname(sdir), 0o555)
before = open(db, "rb").read()
# What the unprivileged user runs and reads, copied into the test's folder (not the checkout's).
scripts = os.path.join(work, "scripts")
os.makedirs(scripts)
shutil.copy(os.path.join(T.ROOT, "scripts", "plot_fit.py"), scripts)
hca_copy = shutil.copy(shutil.which(T.HCA) or T.HCA, os.path.join(work, "hca"))
mpl = os.path.join(work, "mpl")
os.makedirs(mpl)
os.chmod(mpl, 0o777)
env = dict(os.environ, HCA_SCRIPTS_DIR=scripts, MPLCONFIGDIR=mpl)
needed = [study, os.path.join(work, "tiny-scene.toml"), db, os.path.join(scripts, "plot_fit.py")]
as_user = []
if os.geteuid() == 0:
    setpriv = shutil.which("setpriv")
    if not setpriv:
        print("SKIP: running as root without setpriv: a read-only folder cannot be tested")
        sys.exit(77)
    as_user = [setpriv, "--reuid=65534", "--regid=65534", "--clear-groups"]
# The probe asks for what the case needs: run the binary, read every file, find matplotlib.
probe = [subprocess.run(as_user + [hca_copy, "--version"], capture_output=True, text=True, env=env),
         subprocess.run(as_user + ["/usr/bin/python3", "-c",
                                   "import sys, matplotlib; [open(f, 'rb').read(1) for f in sys.argv[1:]]", *needed],
                        capture_output=True, text=True, env=env, cwd=work)]
for p in probe:
    if p.returncode != 0:
        print(f"SKIP: user 65534 cannot run what the read-only case needs here: {p.args}\n   {p.stderr[-300:]}")
        sys.exit(77)


def run_as(*args):
    return subprocess.run(as_user + [hca_copy, *args], capture_output=True, text=True, cwd=work, env=env)


for args in READERS:
    p = run_as(*args)
    created = sorted(set(os.listdir(sdir)) - {"study.sqlite"})
    ok = p.returncode == 0 and not created
    if args[0] == "export":
        ok = ok and p.stdout == good_csv
    if args[0] == "fit":
        ok = ok and "is read-only here: the fit is not recorded" in p.stderr
    expect(ok, f"{args[0]} of a read-only store (as uid 65534): exit 0, nothing created in its folder {created}", p)
expect(open(db, "rb").read() == before, "the read-only store is byte-identical after the readers")
# A sweep into it is refused with a message (it cannot be written), never a crash.
p = run_as("sweep", study, "-q")
expect(p.returncode != 0 and "hca: error:" in p.stderr and "terminate" not in p.stderr,
       "sweep into a read-only store: refused with a message", p)
print("   message:", p.stderr.strip()[:300])
for d in (os.path.dirname(sdir), sdir):
    os.chmod(d, 0o755)
if failures:
    sys.exit(f"FAIL: {failures} check(s)")
