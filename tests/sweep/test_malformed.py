"""Each malformed study in data/bad gives its expected message (a `# expect:` line), names the
place (`# where:` file:line:col fragment), exits 2, and writes nothing."""
import glob
import os
import sys

import sweeptest as T

bad = sorted(glob.glob(os.path.join(T.DATA, "bad", "*.toml")))
assert len(bad) >= 20, f"corpus has only {len(bad)} files"
work = T.workdir("malformed")
failures = 0
for f in bad:
    lines = open(f).read().splitlines()
    expect = next(l.split(":", 1)[1].strip() for l in lines if l.startswith("# expect:"))
    where = next((l.split(":", 1)[1].strip() for l in lines if l.startswith("# where:")), "")
    db = os.path.join(work, os.path.basename(f) + ".d", "study.sqlite")
    for cmd in (["sweep", f, "--db", db], ["sweep", f, "--dry-run", "--db", db]):
        p = T.hca(*cmd, check=False, cwd=work)
        ok = p.returncode == 2 and expect in p.stderr and where in p.stderr
        ok = ok and not os.path.exists(os.path.dirname(db)) and os.listdir(work) == []
        if not ok:
            failures += 1
            print(f"FAIL {os.path.basename(f)} ({cmd[-3] if len(cmd) > 3 else ''}): rc={p.returncode}, "
                  f"want '{expect}' at '{where}'\n  stderr: {p.stderr.strip()}")
    print(f"ok: {os.path.basename(f)}: {p.stderr.strip()}")
if failures:
    sys.exit(1)
print(f"all {len(bad)} malformed studies rejected with exit 2 and nothing written")
