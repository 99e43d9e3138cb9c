"""The data behind Fig. 1 (docs/results.md): a reduced version of studies/fig1a-quick.toml.

Builds a study from studies/fig1a-quick.toml with the same base scene, variables and derived
settings (permeability from A_fluid, d = W / 20), but only two strain rates (12.5 and 25 1/s) and
four values of A_fluid (the quick study's smallest, 1e7 and 3e7 Pa, and its largest), runs it with
`hca sweep --jobs 2`, and checks:

  * strength (peak) at the smallest A within 2 % of the dry value 70 MPa (drained limit);
  * strength at the largest A within 3 % of eq. 11's sigma_min (outcome sigma_min_eq11_Pa);
  * the strength falls along A: s(A_min) > s(1e7 Pa) > s(A_max);
  * rows at different strain rates agree: at each A the first-failure stresses of the two rates
    within 0.5 % of each other (measured <= 0.02 %), the peaks within 2 % (the measured spread is
    printed);
  * no peak is above 1.05 x 70 MPa (a post-failure spike would show up here);
that `hca fit STUDY --law logistic` reads the store, writes fit-logistic.json beside it and
adds a row to the store's `fits` table; and that `hca report STUDY` writes report.md with the Fig. 1a
section and its figures.

Run by ctest (tests/study/CMakeLists.txt) with HCA_BIN = the hca binary; ~25 s on 2 cores.
"""
import json
import os
import shutil
import sqlite3
import subprocess
import sys
import tempfile
import time
import tomllib

HCA = os.environ.get("HCA_BIN", "hca")
ROOT = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
QUICK = os.path.join(ROOT, "studies", "fig1a-quick.toml")

SIGMA_DRY = 70.0e6          # dry strength = sigma_c (model.md sec. 9, 11.6)
RATES = [12.5, 25.0]
A_MID = 1e7
A_PEAK_RATE = 3e7    # where the peak depends most on the rate (quick study: 0.95 %)

failures = []


def check(ok, what):
    print(("ok:   " if ok else "FAIL: ") + what)
    if not ok:
        failures.append(what)


def toml_value(v):
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, list):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    return repr(float(v)) if isinstance(v, float) else str(v)


def reduced_study(path):
    with open(QUICK, "rb") as f:
        q = tomllib.load(f)
    base = os.path.normpath(os.path.join(os.path.dirname(QUICK), q["base"]))
    factors = {f["key"]: f["values"] for f in q["factor"]}
    a_values = sorted(factors["a_fluid"])
    lines = [f"base = {json.dumps(base)}", "", "[study]", 'name = "fig1-reduced"', "series = false", "",
             "[variables]"]
    lines += [f"{k} = {json.dumps(v)}" for k, v in q["variables"].items()]
    for key, values in factors.items():
        if key == "loading.strain_rate":
            values = RATES
        elif key == "a_fluid":
            values = [a_values[0], A_MID, A_PEAK_RATE, a_values[-1]]
        lines += ["", "[[factor]]", 'kind = "grid"', f"key = {json.dumps(key)}", f"values = {toml_value(values)}"]
    lines += ["", "[derive]"] + [f"{json.dumps(k)} = {json.dumps(v)}" for k, v in q["derive"].items()]
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    return a_values[0], a_values[-1]


def main():
    work = os.path.join(tempfile.gettempdir(), f"hca-study-test-{os.getpid()}")
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    study = os.path.join(work, "fig1-reduced.toml")
    a_lo, a_hi = reduced_study(study)
    t0 = time.monotonic()
    p = subprocess.run([HCA, "sweep", study, "--jobs", "2", "-q"], cwd=work, capture_output=True, text=True)
    wall = time.monotonic() - t0
    if p.returncode != 0:
        sys.exit(f"hca sweep exited {p.returncode}:\n{p.stdout}\n{p.stderr}")
    print(f"sweep of {len(RATES)} rates x 4 values of A: {wall:.1f} s wall (--jobs 2)")
    db = os.path.join(work, "results", "fig1-reduced", "study.sqlite")
    con = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
    rows = con.execute('SELECT status, "loading.strain_rate", a_fluid, a_fluid_Pa, strength_Pa, '
                       "first_failure_stress_Pa, sigma_min_eq11_Pa, message FROM results ORDER BY point").fetchall()
    con.close()
    data = {}
    for status, rate, a, a_out, s, ff, smin, msg in rows:
        check(status == "ok", f"run at rate {rate:g} 1/s, A = {a:.3g} Pa finished ok (status {status}: {msg})")
        if status == "ok":
            check(abs(a_out / a - 1) < 1e-9, f"engine A_fluid {a_out:.6g} Pa = the study's {a:.6g} Pa")
            data[(rate, a)] = (s, ff, smin)
            print(f"      rate {rate:5g} 1/s  A = {a:8.3g} Pa  strength {s / 1e6:7.3f} MPa  "
                  f"first failure {ff / 1e6:7.3f} MPa")
    if failures:
        sys.exit(1)
    smin = data[(RATES[0], a_hi)][2]
    print(f"      eq. 11 sigma_min = {smin / 1e6:.3f} MPa, dry = {SIGMA_DRY / 1e6:.1f} MPa")
    for rate in RATES:
        s_lo, s_mid, s_hi = (data[(rate, a)][0] for a in (a_lo, A_MID, a_hi))
        check(abs(s_lo / SIGMA_DRY - 1) <= 0.02,
              f"rate {rate:g}: strength at A = {a_lo:.3g} Pa {s_lo / 1e6:.3f} MPa within 2 % of 70 MPa "
              f"({100 * (s_lo / SIGMA_DRY - 1):+.2f} %)")
        check(abs(s_hi / smin - 1) <= 0.03,
              f"rate {rate:g}: strength at A = {a_hi:.3g} Pa {s_hi / 1e6:.3f} MPa within 3 % of eq. 11 "
              f"{smin / 1e6:.3f} MPa ({100 * (s_hi / smin - 1):+.2f} %)")
        check(s_lo > s_mid > s_hi,
              f"rate {rate:g}: strength falls along A: {s_lo / 1e6:.2f} > {s_mid / 1e6:.2f} > {s_hi / 1e6:.2f} MPa")
    worst = {0: 0.0, 1: 0.0}
    for a in (a_lo, A_MID, A_PEAK_RATE, a_hi):
        for k, name, tol in ((0, "strength", 0.02), (1, "first failure", 0.005)):
            v = [data[(r, a)][k] for r in RATES]
            spread = (max(v) - min(v)) / (sum(v) / len(v))
            worst[k] = max(worst[k], spread)
            check(spread <= tol, f"A = {a:.3g} Pa: {name} at rates {RATES} within {100 * tol:g} % "
                  f"(spread {100 * spread:.3f} %: {', '.join(f'{x / 1e6:.3f}' for x in v)} MPa)")
    print(f"      largest spread between rates: strength {100 * worst[0]:.3f} %, first failure {100 * worst[1]:.3f} %")
    top = max(v[0] for v in data.values())
    check(top <= 1.05 * SIGMA_DRY, f"no peak above 1.05 x 70 MPa (highest {top / 1e6:.3f} MPa)")

    # the store -> fit bridge: hca fit STUDY writes the JSON beside the store and a row of `fits`
    p = subprocess.run([HCA, "fit", study, "--law", "logistic"], cwd=work, capture_output=True, text=True)
    check(p.returncode == 0, f"hca fit STUDY --law logistic exits 0 (got {p.returncode}: {p.stderr.strip()[-300:]})")
    fit_json = os.path.join(work, "results", "fig1-reduced", "fit-logistic.json")
    check(os.path.exists(fit_json), "fit JSON written beside the store (results/<study>/fit-logistic.json)")
    con = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
    fits = con.execute("SELECT law, x_column, y_column, n_points, json_file, parameters FROM fits").fetchall()
    con.close()
    check(len(fits) == 1 and fits[0][:5] == ("logistic", "a_fluid_Pa", "strength_Pa", 8, "fit-logistic.json"),
          f"one row in the store's fits table: {fits[0][:5] if fits else None}")
    if fits:
        params = json.loads(fits[0][5])
        check(set(params) == {"sigma_min", "sigma_max", "x0", "p"}, f"its parameters: {sorted(params)}")

    # the report from the store alone
    p = subprocess.run([HCA, "report", study], cwd=work, capture_output=True, text=True)
    check(p.returncode == 0, f"hca report STUDY exits 0 (got {p.returncode}: {p.stderr.strip()[-300:]})")
    rdir = os.path.join(work, "results", "fig1-reduced")
    md = open(os.path.join(rdir, "report.md")).read() if os.path.exists(os.path.join(rdir, "report.md")) else ""
    check("## Fig. 1a" in md and "### Against the paper" in md, "report.md has the Fig. 1a section and the paper table")
    for f in ("fig1-reduced.png", "fig1-reduced.svg", "fig1-reduced-first-failure.png"):
        check(os.path.exists(os.path.join(rdir, f)), f"report figure {f} written")
    if failures:
        print(f"{len(failures)} check(s) failed; data kept in {work}")
        sys.exit(1)
    shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
