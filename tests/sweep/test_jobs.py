"""--jobs 1 and --jobs 2 give identical outcomes (exact equality: each run is single-threaded and
deterministic, so only the schedule differs)."""
import os

import sweeptest as T

work = T.workdir("jobs")
study = T.write_study(os.path.join(work, "j.toml"), T.GRID.format(name="jobs", reps=3))
a, b = os.path.join(work, "a.sqlite"), os.path.join(work, "b.sqlite")
T.hca("sweep", study, "--db", a, "--jobs", "1")
T.hca("sweep", study, "--db", b, "--jobs", "2")
ra, rb = T.results(a), T.results(b)
assert len(ra) == 12 and all(r["status"] == "ok" for r in ra)
assert len({r["strength_Pa"] for r in ra}) > 4, "replicates should differ (strength_scatter)"
T.same_table(ra, rb, "--jobs 1 vs --jobs 2")
