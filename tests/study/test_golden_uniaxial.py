"""The uniaxial results do not move when the engine is restructured (tests/golden/).

The golden files were written by the engine before the protocol seam (model version hca-model-1,
commit db0f349): three single runs at W/d = 20 (dry; undrained k = 0 with b = 0.1 and b = 1:
summary outcomes and series) and the results table of the quick Fig. 1 study
(studies/fig1a-quick.toml, 36 runs, exported by `hca export`). This test reruns the single runs
and the study's 24 runs at 12.5 and 25 1/s with the current binary and compares every numeric
outcome to 1e-6 relative (the 6.25 1/s row is left out for time: it cost 57 % of the sweep). The run ids are not
compared: the model version moved to hca-model-2 (the pore-volume rule of the plastic return
changed wet plastic results), and a run id hashes it; the study's rows are matched by (rate, A_fluid).

Exempt, with the reason:
  * wall_s, element_steps_per_s: machine timing;
  * fluid_mass_balance_error: zero to rounding; checked to stay below 1e-12, not digit for digit;
  * implicit_filtration_iterations: solver work, not a result (the implicit filtration's CG is
    preconditioned by a kept Cholesky factorization since the golden files were written: about
    20x fewer iterations to the same tolerance);
  * c_solid_*, a_fluid_c_solid_*: their modulus convention is a choice, that of
    laws-common/hca/laws_common/c_solid.hpp (shared by the engine and the fitter; tested at
    hand-computed points by CSolid.* in tests/engine/test_laws.cpp; the engine's convention did
    not change, so they still agree; listed so that a deliberate change of convention moves only
    them);
  * series columns that did not exist before are ignored (new columns may be added).

Run by ctest (tests/study/CMakeLists.txt) with HCA_BIN; about 40 s on 2 cores.
"""
import csv
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

from study_util import HCA, ROOT, reduced_study
GOLD = os.path.join(ROOT, "tests", "golden")
REL = 1e-6
EXEMPT = ("wall_s", "element_steps_per_s", "implicit_filtration_iterations", "c_solid_",
          "a_fluid_c_solid_")
RATES = [12.5, 25.0]  # the rows of the quick Fig. 1 table compared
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

    # the quick Fig. 1 study's results table, at its two faster rates (24 of the 36 golden rows:
    # the 6.25 1/s row would cost 57 % of the sweep and tests nothing the others do not)
    study = os.path.join(work, "golden-fig1a.toml")
    reduced_study(os.path.join(ROOT, "studies", "fig1a-quick.toml"), study, "golden-fig1a",
                  levels={"loading.strain_rate": RATES})
    p = subprocess.run([HCA, "sweep", study, "--jobs", "2", "-q"], cwd=work, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"hca sweep exited {p.returncode}:\n{p.stdout}\n{p.stderr}")
    table = os.path.join(work, "fig1a-quick.csv")
    p = subprocess.run([HCA, "export", study, "--out", table], cwd=work, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"hca export exited {p.returncode}:\n{p.stderr}")
    key = lambda r: (float(r["loading.strain_rate"]), float(r["a_fluid"]))
    now = {key(r): r for r in read_csv(table)}
    gold = [g for g in read_csv(os.path.join(GOLD, "fig1a-quick-results.csv"))
            if float(g["loading.strain_rate"]) in RATES]
    check(len(now) == len(gold) == 24, f"fig1a-quick: {len(now)} runs == golden {len(gold)} (24)")
    for g in gold:
        r = now.get(key(g))
        check(r is not None, f"fig1a-quick: golden point {g['point']} in the table")
        if r is None:
            continue
        for k, v in g.items():
            if exempt(k) or k in ("message", "run_id", "point"):
                continue
            same(r.get(k), v, f"fig1a-quick point {g['point']}: {k}")
    print(f"fig1a-quick: {len(gold)} runs compared (rates {RATES} 1/s)")
    print(f"largest relative difference: {worst[0]:.3g} ({worst[1]})")
    if failures:
        print(f"{len(failures)} differences beyond {REL:g} relative")
        sys.exit(1)
    shutil.rmtree(work, ignore_errors=True)
    print("all golden values reproduced")


main()
