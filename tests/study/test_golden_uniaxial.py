"""The uniaxial results do not move when the engine is restructured (tests/golden/).

The golden files were written by the engine before the protocol seam (model version hca-model-1,
commit db0f349): three single runs at W/d = 20 (dry; undrained k = 0 with b = 0.1 and b = 1:
summary outcomes and series) and the results table of the quick Fig. 1 study
(studies/fig1a-quick.toml, 36 runs, exported by `hca export`). This test reruns all of them with
the current binary and compares every numeric outcome to 1e-6 relative. The run ids are not
compared: the model version moved to hca-model-2 (the pore-volume rule of the plastic return
changed wet plastic results), and a run id hashes it; the study's rows are matched by point.

Exempt, with the reason:
  * wall_s, element_steps_per_s: machine timing;
  * fluid_mass_balance_error: zero to rounding; checked to stay below 1e-12, not digit for digit;
  * implicit_filtration_iterations: solver work, not a result (the implicit filtration's CG is
    preconditioned by a kept Cholesky factorization since the golden files were written: about
    20x fewer iterations to the same tolerance);
  * c_solid_*, a_fluid_c_solid_*: their modulus convention is a choice, checked against
    engine/laws/c_solid.hpp in tests/fit (the engine's convention did not change, so they still
    agree; listed so that a deliberate change of convention moves only them);
  * series columns that did not exist before are ignored (new columns may be added).

Run by ctest (tests/study/CMakeLists.txt) with HCA_BIN; about 80 s on 2 cores.
"""
import csv
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

HCA = os.environ.get("HCA_BIN", "hca")
ROOT = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
GOLD = os.path.join(ROOT, "tests", "golden")
REL = 1e-6
EXEMPT = ("wall_s", "element_steps_per_s", "implicit_filtration_iterations", "c_solid_",
          "a_fluid_c_solid_")
RUNS = {
    "dry": ["scenes/uniaxial-dry.toml", "--set", "sample.element_size=0.0005"],
    "undrained_b01": ["scenes/uniaxial-wet.toml", "--set", "sample.element_size=0.0005",
                      "--set", "solid.permeability=0"],
    "undrained_b1": ["scenes/uniaxial-wet.toml", "--set", "sample.element_size=0.0005",
                     "--set", "solid.permeability=0", "--set", "solid.pore_pressure_factor=1"],
}
failures = []
worst = [0.0, ""]


def check(ok, what):
    if not ok:
        print("FAIL: " + what)
        failures.append(what)


def exempt(key):
    return any(key.startswith(e) for e in EXEMPT)


def same(a, b, what):
    """a (now) against b (golden): equal strings, or numbers within REL."""
    if isinstance(b, str) or isinstance(a, str):
        try:
            fa, fb = float(a), float(b)
        except (TypeError, ValueError):
            check(a == b, f"{what}: {a!r} == golden {b!r}")
            return
        a, b = fa, fb
    if b is None or a is None:
        check(a is None and b is None, f"{what}: {a!r} == golden {b!r}")
        return
    if isinstance(b, bool) or isinstance(a, bool):
        check(a == b, f"{what}: {a!r} == golden {b!r}")
        return
    if math.isnan(b) or math.isnan(a):
        check(math.isnan(a) and math.isnan(b), f"{what}: {a} == golden {b}")
        return
    if what.endswith("fluid_mass_balance_error"):
        # zero to rounding: both must stay at rounding level (|e| < 1e-12), not equal in their
        # last digits (the implicit solver's path changes them: 1.45e-14 became 1.59e-14)
        check(abs(a) < 1e-12 and abs(b) < 1e-12, f"{what}: {a!r} (golden {b!r}) at rounding level")
        return
    scale = max(abs(b), 1e-300)
    rel = abs(a - b) / scale
    if rel > worst[0]:
        worst[0], worst[1] = rel, what
    check(rel <= REL or abs(a - b) < 1e-300, f"{what}: {a!r} vs golden {b!r} (rel {rel:.3g})")


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main():
    work = os.path.join(tempfile.gettempdir(), f"hca-golden-{os.getpid()}")
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    for name, args in RUNS.items():
        out = os.path.join(work, name)
        p = subprocess.run([HCA, "run", *args, "--out", out], cwd=ROOT, capture_output=True, text=True)
        if p.returncode != 0:
            sys.exit(f"hca run {name} exited {p.returncode}:\n{p.stderr}")
        with open(os.path.join(out, "summary.json")) as f:
            now = json.load(f)
        with open(os.path.join(GOLD, name + ".json")) as f:
            gold = json.load(f)
        for k, v in gold["outcomes"].items():
            if exempt(k):
                continue
            check(k in now["outcomes"], f"{name}: outcome {k} present")
            if k in now["outcomes"]:
                same(now["outcomes"][k], v, f"{name}: {k}")
        rows_now = read_csv(os.path.join(out, "series.csv"))
        rows_gold = read_csv(os.path.join(GOLD, name + "-series.csv"))
        check(len(rows_now) == len(rows_gold), f"{name}: {len(rows_now)} series rows == golden {len(rows_gold)}")
        for r, (a, b) in enumerate(zip(rows_now, rows_gold)):
            for k in b:
                same(a.get(k), b[k], f"{name}: series row {r} {k}")
        print(f"{name}: {len(gold['outcomes'])} outcomes and {len(rows_gold)} series rows compared")

    # the quick Fig. 1 study's results table
    shutil.copytree(os.path.join(ROOT, "studies"), os.path.join(work, "studies"))
    shutil.copytree(os.path.join(ROOT, "scenes"), os.path.join(work, "scenes"))
    p = subprocess.run([HCA, "sweep", "studies/fig1a-quick.toml", "--jobs", "2", "-q"], cwd=work,
                       capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"hca sweep exited {p.returncode}:\n{p.stdout}\n{p.stderr}")
    table = os.path.join(work, "fig1a-quick.csv")
    p = subprocess.run([HCA, "export", "studies/fig1a-quick.toml", "--out", table], cwd=work,
                       capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"hca export exited {p.returncode}:\n{p.stderr}")
    now = {r["point"]: r for r in read_csv(table)}
    gold = read_csv(os.path.join(GOLD, "fig1a-quick-results.csv"))
    check(len(now) == len(gold), f"fig1a-quick: {len(now)} runs == golden {len(gold)}")
    for g in gold:
        r = now.get(g["point"])
        check(r is not None, f"fig1a-quick: golden point {g['point']} in the table")
        if r is None:
            continue
        for k, v in g.items():
            if exempt(k) or k in ("message", "run_id"):
                continue
            same(r.get(k), v, f"fig1a-quick point {g['point']}: {k}")
    print(f"fig1a-quick: {len(gold)} runs compared")
    print(f"largest relative difference: {worst[0]:.3g} ({worst[1]})")
    if failures:
        print(f"{len(failures)} differences beyond {REL:g} relative")
        sys.exit(1)
    shutil.rmtree(work, ignore_errors=True)
    print("all golden values reproduced")


main()
