"""The stability map's quick variant (docs/stability.md): every run ends classified.

Runs studies/stability-map-quick.toml (24 runs: 3 Latin-hypercube points over the map's ranges at
W/d 8-12 and 10-100 1/s, x both scenes x both pore-volume rules x both closures) with
`hca sweep --jobs 2` into a temporary store, classifies every run with scripts/stability_map.py
(its classify() on the store's `hca export`), and checks:

  * every run of the design was run (distinct runs in the store = runs classified);
  * every run is `ok` within its energy and fluid-mass balance bounds, a named stop
    (max_strain, max_steps, max_time) or a named failure; none GARBAGE, UNFINISHED or UNKNOWN;
  * findings F1 and F2 of docs/stability.md (fixed): the shear run whose layer breaks while it is
    pressed in stage 1 (shear, plane stress, "stress" rule, layer b = 1) ends with the named
    failure `stage1_failure`, and its plane-strain twin, whose pressure updates lose their root,
    with `fluid_unconverged`: the quick design holds at least one of each (at the identified layer,
    two stage-1 failures: the biot-rule twin in plane stress breaks while pressed too);
  * the classifier itself tells a garbage `ok` from a good one: synthetic rows out of each bound,
    with a NaN strength or with a counted event are not classified `ok`.

Run by ctest (tests/study/CMakeLists.txt, label study) with HCA_BIN = the hca binary.
"""
import importlib.util
import os
import shutil
import sqlite3
import subprocess
import sys
import tempfile
import time

HCA = os.environ.get("HCA_BIN", "hca")
ROOT = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
QUICK = os.path.join(ROOT, "studies", "stability-map-quick.toml")
SCRIPT = os.path.join(ROOT, "scripts", "stability_map.py")

failures = []


def check(ok, what):
    print(("ok:   " if ok else "FAIL: ") + what)
    if not ok:
        failures.append(what)


def classifier():
    spec = importlib.util.spec_from_file_location("stability_map", SCRIPT)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def synthetic_rows(m):
    good = {"status": "ok", "status_class": "finished", "strength_Pa": "6.5e7", "strain_at_peak": "0.0046",
            "energy_balance_error": "1e-4",
            "fluid_mass_change_kg": "-1e-9", "fluid_mass_balance_error": "1e-14",
            "filtration_unconverged_steps": "0", "pressure_no_root_element_steps": "0"}
    check(m.classify(good)[0] == "ok", "a run within its bounds is ok")
    cases = {
        "energy balance out of bound": {"energy_balance_error": str(2 * m.ENERGY_BOUND)},
        "negative energy balance out of bound": {"energy_balance_error": str(-2 * m.ENERGY_BOUND)},
        "mass balance out of bound": {"fluid_mass_balance_error": str(2 * m.MASS_BOUND)},
        "NaN strength": {"strength_Pa": "nan"},
        "empty strength": {"strength_Pa": ""},
        "a peak at zero strain": {"strain_at_peak": "0"},
        "NaN energy balance": {"energy_balance_error": "nan"},
        "empty mass balance in a fluid run": {"fluid_mass_balance_error": ""},
        "an unconverged filtration step": {"filtration_unconverged_steps": "3"},
        "an element without a pressure root": {"pressure_no_root_element_steps": "1"},
    }
    for what, change in cases.items():
        row = dict(good, **change)
        c = m.classify(row)[0]
        check(c != "ok", f"{what}: classified {c}, not ok")
    # a status is read by its class (the store's status_class column), whatever its name
    check(m.classify(dict(good, status="max_steps", status_class="not_fitted"))[0] == "stop:max_steps",
          "max_steps (class not_fitted) is a stop")
    check(m.classify(dict(good, status="unstable", status_class="failed"))[0] == "fail:unstable",
          "unstable (class failed) is a failure")
    check(m.classify(dict(good, status="stage1_failure", status_class="failed"))[0] == "fail:stage1_failure",
          "a kind's own status of class failed is a failure")
    check(m.classify(dict(good, status="running", status_class=""))[0] == "UNFINISHED", "running is unfinished")


def main():
    m = classifier()
    synthetic_rows(m)
    tmp = tempfile.mkdtemp(prefix="hca-stability-")
    try:
        db = os.path.join(tmp, "quick.sqlite")
        t0 = time.time()
        p = subprocess.run([HCA, "sweep", QUICK, "--jobs", "2", "--db", db, "-q"],
                           capture_output=True, text=True)
        print(f"sweep: exit {p.returncode}, {time.time() - t0:.1f} s")
        check(p.returncode == 0, "hca sweep of the quick map exits 0")
        if p.returncode != 0:
            print(p.stderr[-3000:])
            return 1
        with sqlite3.connect(f"file:{db}?mode=ro", uri=True) as con:
            runs = con.execute("SELECT count(*) FROM runs").fetchone()[0]
            statuses = dict(con.execute("SELECT status, count(*) FROM runs GROUP BY status"))
        print(f"store: {runs} runs, by status {statuses}")
        check(runs == 24, f"the design's 24 distinct runs are in the store ({runs})")
        p = subprocess.run([sys.executable, SCRIPT, "--hca", HCA, "--db", db,
                            "--table", os.path.join(tmp, "table.md"), QUICK],
                           capture_output=True, text=True)
        print(p.stdout)
        print(p.stderr)
        check(p.returncode == 0, "the classifier runs")
        check(f"{runs} runs:" in p.stdout, "the classifier read every run")
        rows = m.export_rows(HCA, QUICK, db)[1]
        check(len(rows) == runs, f"the export holds every run ({len(rows)})")
        named = {"stage1_failure": 0, "fluid_unconverged": 0}
        for r in rows:
            c, why = m.classify(r)
            if c.startswith("fail:") and c[5:] in named:
                named[c[5:]] += 1
                print(f"finding {'F1' if c[5:] == 'stage1_failure' else 'F2'} (docs/stability.md): "
                      f"point {r['point']} run {r['run_id']}: {c} {why}")
            check(c == "ok" or c.startswith("stop:") or c.startswith("fail:"),
                  f"point {r['point']} run {r['run_id']} ({r['scene.kind']}, {r['scene.plane']}, "
                  f"{r['fluid.pore_volume_rule']}) is {c} {why}".rstrip())
        # at least one each: at the identified layer (hca-model-4, Y0 = 13.56 MPa) the biot-rule twin
        # of finding F1's point in plane stress (point 22) breaks while it is pressed too
        check(named["stage1_failure"] >= 1 and named["fluid_unconverged"] >= 1,
              f"each fixed finding's run ends with its named failure ({named})")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    if failures:
        print(f"{len(failures)} check(s) failed")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
