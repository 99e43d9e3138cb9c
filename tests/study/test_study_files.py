"""Every committed study file still expands, and the fast Fig. 1 studies are their full ones' design.

  * every studies/*.toml and bench/*.toml with a [study] table: `hca sweep FILE --dry-run` exits 0
    and lists its points (a renamed or removed parameter, or a value out of its range, fails here
    before anyone spends an hour on the study);
  * studies/fig1X-fast.toml is studies/fig1X-full.toml with the mass scaling only: the same points
    (rate, A_fluid, resolution, derived permeability and element size, in the same order), the fast
    file setting numerics.inertia_strain_rate = 25 and the full one leaving it out (so the
    comparison of bench/mass_scaling_error.py measures the mass scaling and nothing else).

Run by ctest (tests/study/CMakeLists.txt) with HCA_BIN = the hca binary; about 2 s.
"""
import glob
import os
import re
import subprocess
import tomllib

from study_util import HCA, ROOT, check, finish, workdir

work = workdir("study-files")


def dry_run(path):
    db = os.path.join(work, os.path.basename(path) + ".sqlite")
    return subprocess.run([HCA, "sweep", path, "--dry-run", "--db", db], capture_output=True, text=True)


def points(stdout):
    """The point lines of a dry run without their run ids and status: '<index> <settings>'."""
    out = []
    for line in stdout.splitlines():
        m = re.match(r"^(\d+) [0-9a-f]{16} \S+ (.*)$", line)
        if m:
            out.append(f"{m.group(1)} {m.group(2)}")
    return out


files = sorted(glob.glob(os.path.join(ROOT, "studies", "*.toml")) + glob.glob(os.path.join(ROOT, "bench", "*.toml")))
studies = [f for f in files if isinstance(tomllib.load(open(f, "rb")).get("study"), dict)]  # not calibrations
check(len(studies) >= 25, f"{len(studies)} study files found (>= 25)")
for f in studies:
    p = dry_run(f)
    n = len(points(p.stdout))
    rel = os.path.relpath(f, ROOT)
    check(p.returncode == 0 and n > 0, f"{rel}: dry run exit {p.returncode}, {n} points" +
          ("" if p.returncode == 0 else f": {p.stderr.strip()[:300]}"))

for panel in ("fig1a", "fig1b"):
    full_f = os.path.join(ROOT, "studies", f"{panel}-full.toml")
    fast_f = os.path.join(ROOT, "studies", f"{panel}-fast.toml")
    full, fast = tomllib.load(open(full_f, "rb")), tomllib.load(open(fast_f, "rb"))
    pf, pq = points(dry_run(full_f).stdout), points(dry_run(fast_f).stdout)
    check(len(pf) == 80 and pf == pq, f"{panel}: fast and full studies have the same {len(pf)} points")
    inertia = lambda t: t.get("base", {}).get("numerics", {}).get("inertia_strain_rate")
    check(inertia(full) is None and inertia(fast) == 25.0,
          f"{panel}: inertia_strain_rate full {inertia(full)}, fast {inertia(fast)} (None and 25)")
    strip = lambda t: {k: v for k, v in t.get("base", {}).items() if k != "numerics"}
    check(strip(full) == strip(fast) and full.get("factor") == fast.get("factor")
          and full.get("derive") == fast.get("derive"),
          f"{panel}: base (but numerics), factors and derive equal")

finish(work)
