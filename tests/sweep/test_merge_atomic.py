"""A merge that fails changes nothing (it merges into OUT.merging and renames that over OUT at the end): with a mismatched (different study) or damaged second input,
OUT stays byte-identical (or absent if it did not exist), no temporary file stays behind, and the
exit status is non-zero with a message; a failed merge into a new OUT leaves no OUT.lock. A good merge afterwards still works."""
import hashlib
import os
import sys

import sweeptest as T

work = T.workdir("merge-atomic")
study = T.write_study(os.path.join(work, "a.toml"), T.GRID.format(name="a", reps=2))  # 8 runs
other = T.write_study(os.path.join(work, "b.toml"), T.GRID.format(name="b", reps=1).replace("60, 80", "61, 81"))
s0, s1 = (os.path.join(work, f"s{i}.sqlite") for i in (0, 1))
T.hca("sweep", study, "--shard", "0/2", "--db", s0, "-q")
T.hca("sweep", study, "--shard", "1/2", "--db", s1, "-q")
b = os.path.join(work, "b.sqlite")
T.hca("sweep", other, "--db", b, "-q")
bad = os.path.join(work, "damaged.sqlite")
data = bytearray(open(s1, "rb").read())
data[len(data) // 2 // 4096 * 4096: len(data) // 2 // 4096 * 4096 + 8192] = b"\xa5" * 8192
open(bad, "wb").write(data)
failures = 0


def digest(p):
    return hashlib.sha256(open(p, "rb").read()).hexdigest() if os.path.exists(p) else None


def leftovers(out):
    return sorted(f for f in os.listdir(os.path.dirname(out)) if f.startswith(os.path.basename(out) + "."))


def check(name, out, inputs, expect):
    global failures
    before = digest(out)
    p = T.hca("merge", out, *inputs, check=False)
    # Only OUT's lock file (not a store: a sweep or a good merge leaves one too) may be left next to
    # an OUT that existed; a failed merge into a new OUT removes the lock it created.
    ok = p.returncode != 0 and expect in p.stderr and digest(out) == before and \
        set(leftovers(out)) <= ({os.path.basename(out) + ".lock"} if before is not None else set())
    print(f"{'ok' if ok else 'FAIL'}: {name}: exit {p.returncode}, OUT "
          f"{'absent' if before is None else 'unchanged'} ({leftovers(out)}): {p.stderr.strip()[:200]}")
    failures += not ok


new = os.path.join(work, "new", "out.sqlite")
os.makedirs(os.path.dirname(new))
check("merge into a new OUT, second input of another study", new, [s0, b], "different design")
check("merge into a new OUT, second input damaged", new, [s0, bad], "damaged")
out = os.path.join(work, "out.sqlite")
T.hca("merge", out, s0)
check("merge into an existing OUT, second input of another study", out, [s1, b], "different design")
check("merge into an existing OUT, second input damaged", out, [s1, bad], "damaged")
check("merge into an existing OUT, second input missing", out, [s1, os.path.join(work, "none.sqlite")],
      "does not exist")
# The failed merges did not get in the way of a good one.
T.hca("merge", out, s1)
ref = os.path.join(work, "ref.sqlite")
T.hca("sweep", study, "--db", ref, "-q")
T.same_table(T.results(out), T.results(ref), "merged after failed merges vs unsharded")
assert T.query(out, "PRAGMA integrity_check")[0][0] == "ok"
if failures:
    sys.exit(f"FAIL: {failures} case(s)")
