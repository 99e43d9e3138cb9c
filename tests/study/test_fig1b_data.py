"""The data behind Fig. 1b (b = 1, docs/results.md): a reduced version of studies/fig1b-quick.toml.

Runs the quick study's base, variables and derived settings (W/d = 20) at two strain rates (12.5 and
25 1/s) and five values of A_fluid (its smallest 1e4 Pa, 1e6, 1e7, 1e8 and its largest 1e10 Pa), plus one
undrained run (k = 0) of the same scene, then `hca report` on the store. Checks:

  * strength falls from near sigma_max to near sigma_min: the peak at A = 1e4 Pa within 2 % of the
    dry 70 MPa; the first failure at the largest A within the drained-rim effect below of eq. 11;
  * the first-failure stress of the two rates agrees within 0.5 % at each A (measured <= 0.02 %);
    the peak's spread is printed, not bounded (it moves with the rate where the rim carries load);
  * the undrained end k = 0: strength within 0.5 % of eq. 11's 32.65 MPa (measured -0.27 %, the
    equation of state's nonlinearity, model.md 11.11);
  * the largest finite A (1e10 Pa): the first failure within 1.5 % below eq. 11 (measured -1.03 %).
    The lateral faces' end elements are held at P0 whatever k is: a drained rim one element wide
    that stays drained at any A (docs/model.md "Fluid boundaries"; -0.8 % for b = 0.1 at W/d = 20);
  * `hca report` writes report.md with the Fig. 1 section, the fitted p, sigma_min and sigma_max
    of both curves, and its figures (PNG + SVG).

Run by ctest (tests/study/CMakeLists.txt) with HCA_BIN = the hca binary.
"""
import os

from study_util import HCA, ROOT, check, finish, reduced_study, rows, run, workdir

QUICK = os.path.join(ROOT, "studies", "fig1b-quick.toml")
SIGMA_DRY = 70.0e6
EQ11_B1 = 32.65e6            # verification.md sec. 4, b = 1
RATES = [12.5, 25.0]
A_VALUES = [1e4, 1e6, 1e7, 1e8, 1e10]
RIM_TOL = 0.015              # largest finite A: first failure at most 1.5 % below eq. 11 (measured -1.03 %)


def main():
    work = workdir("fig1b-test")
    study = os.path.join(work, "fig1b-reduced.toml")
    reduced_study(QUICK, study, "fig1b-reduced", {"loading.strain_rate": RATES, "a_fluid": A_VALUES})
    run(["sweep", study, "--jobs", "2", "-q"], work, f"sweep of {len(RATES)} rates x {len(A_VALUES)} values of A")
    db = os.path.join(work, "results", "fig1b-reduced", "study.sqlite")
    data = {}
    for status, msg, rate, a, s, ff, smin in rows(db, ["loading.strain_rate", "a_fluid", "strength_Pa",
                                                      "first_failure_stress_Pa", "sigma_min_eq11_Pa"]):
        check(status == "ok", f"run at {rate:g} 1/s, A = {a:.3g} Pa finished ok ({status}: {msg})")
        data[(rate, a)] = (s, ff, smin)
        print(f"      rate {rate:5g} 1/s  A = {a:8.3g} Pa  peak {s / 1e6:7.3f} MPa  first failure {ff / 1e6:7.3f} MPa")
    smin = data[(RATES[0], A_VALUES[0])][2]
    check(abs(smin / EQ11_B1 - 1) < 5e-4, f"outcome sigma_min_eq11_Pa {smin / 1e6:.3f} MPa is eq. 11's 32.65 MPa")
    for rate in RATES:
        s_lo = data[(rate, A_VALUES[0])][0]
        check(abs(s_lo / SIGMA_DRY - 1) <= 0.02, f"rate {rate:g}: peak at A = 1e4 Pa {s_lo / 1e6:.3f} MPa within 2 % "
              f"of 70 MPa ({100 * (s_lo / SIGMA_DRY - 1):+.2f} %)")
        ff_hi = data[(rate, A_VALUES[-1])][1]
        dev = ff_hi / EQ11_B1 - 1
        check(-RIM_TOL <= dev <= 0.005, f"rate {rate:g}: first failure at A = 1e10 Pa {ff_hi / 1e6:.3f} MPa within "
              f"the drained rim's {100 * RIM_TOL:.1f} % below eq. 11 ({100 * dev:+.2f} %)")
        # through the transition (up to 1e8 Pa) the first failure falls; beyond, it climbs back a
        # little from a dip below eq. 11 (measured 32.04 MPa at 1e8 Pa, 32.31 at 1e10 Pa: the
        # stiffer undrained core, docs/results.md), so the largest A is checked against eq. 11 above
        ffs = [data[(rate, a)][1] for a in A_VALUES if a <= 1e8]
        check(all(x > y for x, y in zip(ffs, ffs[1:])), f"rate {rate:g}: first failure falls along A up to 1e8 Pa: "
              f"{', '.join(f'{x / 1e6:.2f}' for x in ffs)} MPa")
    for a in A_VALUES:
        for k, name, tol in ((1, "first failure", 0.005), (0, "peak", None)):
            v = [data[(r, a)][k] for r in RATES]
            spread = (max(v) - min(v)) / (sum(v) / len(v))
            if tol is None:
                print(f"      A = {a:.3g} Pa: {name} spread between rates {100 * spread:.3f} % (reported, not bounded)")
            else:
                check(spread <= tol, f"A = {a:.3g} Pa: {name} at rates {RATES} within {100 * tol:.1f} % "
                      f"(spread {100 * spread:.3f} %)")

    # the undrained end, k = 0, at the study's resolution (W/d = 20)
    scene = os.path.join(ROOT, "scenes", "uniaxial-wet.toml")
    out = os.path.join(work, "undrained")
    run(["run", scene, "--set", "solid.permeability=0", "--set", "solid.pore_pressure_factor=1",
         "--set", "sample.element_size=0.0005", "--out", out, "-q"], work, "undrained run (k = 0)")
    import json
    summ = json.load(open(os.path.join(out, "summary.json")))
    s0 = summ["outcomes"]["strength_Pa"] if "outcomes" in summ else summ["strength_Pa"]
    check(abs(s0 / EQ11_B1 - 1) <= 0.005, f"undrained (k = 0) strength {s0 / 1e6:.3f} MPa within 0.5 % of eq. 11's "
          f"32.65 MPa ({100 * (s0 / EQ11_B1 - 1):+.2f} %)")

    # the report from the store
    run(["report", study], work, "hca report")
    rdir = os.path.join(work, "results", "fig1b-reduced")
    md = open(os.path.join(rdir, "report.md")).read()
    check("## Fig. 1b" in md, "report.md has the Fig. 1b section")
    for what in ("| p |", "| σmin (MPa) |", "| σmax (MPa) |", "transition", "rows at different rates"):
        check(what in md, f"report.md's table against the paper has the row '{what}'")
    for f in ("fig1b-reduced.png", "fig1b-reduced.svg", "fig1b-reduced-first-failure.png",
              "fig1b-reduced-first-failure.svg"):
        p = os.path.join(rdir, f)
        check(os.path.exists(p) and os.path.getsize(p) > 1000, f"report figure {f} written")
    finish(work)


if __name__ == "__main__":
    main()
