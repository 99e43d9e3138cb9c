"""A design too large to hold is refused before it is allocated: a replicates count of 1e10, a
sample count over the cap, a product of factors over the cap. Each refusal is quick (< 2 s), small
(peak RSS < 100 MB, measured with getrusage), exits 2 and names file:line, the factor, the count
and what is allowed."""
import os
import resource
import subprocess
import sys
import time

import sweeptest as T

work = T.workdir("limits")
CAP = 100000
failures = 0


def refused(name, body, *args, expect):
    global failures
    study = T.write_study(os.path.join(work, name + ".toml"), f'[study]\nname = "{name}"\n' + body)
    # Each case in a fresh child of its own (ru_maxrss of RUSAGE_CHILDREN is the largest child so far).
    code = ("import resource, subprocess, sys, time; t = time.time(); "
            "p = subprocess.run(sys.argv[1:], capture_output=True, text=True); "
            "print(p.returncode, time.time() - t, resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss); "
            "sys.stderr.write(p.stderr)")
    p = subprocess.run([sys.executable, "-c", code, T.HCA, "sweep", study, *args, "--db",
                        os.path.join(work, name, "study.sqlite")], capture_output=True, text=True)
    rc, secs, rss_kb = p.stdout.split()
    rc, secs, rss_mb = int(rc), float(secs), int(rss_kb) / 1024
    ok = rc == 2 and secs < 2.0 and rss_mb < 100 and all(e in p.stderr for e in expect) \
        and not os.path.exists(os.path.join(work, name, "study.sqlite"))
    print(f"{'ok' if ok else 'FAIL'}: {name} {' '.join(args)}: exit {rc}, {secs:.2f} s, peak RSS {rss_mb:.0f} MB: "
          f"{p.stderr.strip()[:300]}")
    if not ok:
        failures += 1
        print("   expected exit 2, < 2 s, < 100 MB, nothing written, and", expect)


for args in ([], ["--dry-run"]):
    refused("reps", '[[factor]]\nkind = "replicates"\nn = 10000000000\n', *args,
            expect=["reps.toml:6:5", "n = 10000000000", "replicates factor", f"at most {CAP}"])
refused("lhs", '[[factor]]\nkind = "lhs"\nn = 2000000\nseed = 1\nranges = { "loading.strain_rate" = [10, 100] }\n',
        "--dry-run", expect=["lhs.toml:6:5", "n = 2000000", "lhs factor", f"at most {CAP}"])
refused("linspace", '[[factor]]\nkind = "grid"\nkey = "loading.strain_rate"\nlinspace = [10, 100, 5000000]\n',
        "--dry-run", expect=["linspace.toml:7:22", "5000000", "grid factor"])
# Each factor is small, their product is not: refused at the factor that crosses the cap.
refused("product", '[[factor]]\nkind = "replicates"\nn = 1000\n'
        '[[factor]]\nkind = "grid"\nkey = "loading.strain_rate"\nlinspace = [10, 100, 1000]\n',
        "--dry-run", expect=["product.toml:7:1", "1000 levels", "1000000 points", f"more than the {CAP}"])
if failures:
    sys.exit(f"FAIL: {failures} case(s)")
