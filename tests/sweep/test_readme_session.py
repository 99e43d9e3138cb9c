"""The newcomer's session in README.md is a test: every ```sh block after a `<!-- newcomer-session -->`
marker is extracted, in order, and run with bash -e in a scratch copy of scenes/ and studies/
(build/app/hca is the binary under test). Each command must succeed and leave what the README says."""
import os
import re
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
HCA = os.environ["HCA_BIN"]
readme = open(os.path.join(ROOT, "README.md")).read()
blocks = re.findall(r"<!-- newcomer-session -->\s*```sh\n(.*?)```", readme, re.S)
if len(blocks) < 2:
    sys.exit(f"FAIL: README.md has {len(blocks)} newcomer-session blocks, want the scene and the study blocks")
script = "set -e\nset -x\n" + "\n".join(blocks)

work = tempfile.mkdtemp(prefix="hca-readme-session-")
for d in ("scenes", "studies"):
    shutil.copytree(os.path.join(ROOT, d), os.path.join(work, d))
os.makedirs(os.path.join(work, "build", "app"))
os.symlink(HCA, os.path.join(work, "build", "app", "hca"))
p = subprocess.run(["bash", "-c", script], cwd=work, capture_output=True, text=True, timeout=280)
print(p.stdout[-4000:])
print(p.stderr[-4000:])
if p.returncode != 0:
    sys.exit(f"FAIL: the README session stopped with exit {p.returncode} (see the trace above)")
for f in ("out/run1/summary.json", "out/short/series.csv", "out/curve.csv", "out/grid.csv",
          "results/example-grid/study.sqlite"):
    if not os.path.exists(os.path.join(work, f)):
        sys.exit(f"FAIL: the session did not write {f}")
if len(open(os.path.join(work, "out/grid.csv")).read().splitlines()) != 13:
    sys.exit("FAIL: out/grid.csv should hold the 12 runs of example-grid")
print(f"ok: the README session ran ({sum(len(b.splitlines()) for b in blocks)} lines)")
shutil.rmtree(work)
