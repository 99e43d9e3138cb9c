"""The data behind Figs. 4, 5 and 7 (the shear scene, docs/model.md "The shear scene"): the quick
studies studies/fig4-quick.toml, fig5-quick.toml and fig7-quick.toml end to end.

Each study is swept into its own store (`hca sweep studies/<s>.toml --jobs 2 --db <tmp>/<s>/study.sqlite`,
every run 'ok'), then `hca report` on the store must exit 0 and write report.md and report.json
beside it, report.json's "sections" naming fig4, fig5 or fig7. The figures' data are then checked
from the store, independently of the report:

  * Fig. 4 (tau_c against sigma_N, k = 0): tau_c rises strictly with sigma_N along one concave
    branch (every slope between neighbouring points below the one before it: the identified
    interface yields before it fails at every sigma_N); the hinge fit is printed;
  * Fig. 5a (tau_c against A' at sigma_N = 41.7 MPa, 50 and 25 1/s; the undrained = 1 rows, the
    k = 0 limit, are not on the curve): either an interior minimum of the rate-averaged curve
    deeper than three times the spread between the two rates at equal A', or none, and then tau_c
    at the smallest A' below that at the largest by more than three times the spread (the monotone
    fall of the continuum limit as A' decreases, model.md 11c item 18);
  * Fig. 5b: at the peak, the layer's pore pressure (the profile 'peak' over the layer's rows, taken
    from the run's derived layout, and the outcome pore_pressure_centre_at_peak_Pa) is lower at the
    largest A' than at the smallest (50 1/s). The outcome layer_pore_pressure_Pa is the layer's at
    the end of stage 1 (the pre-load, before shear: 16.58 MPa at every A'), so it is printed, not
    compared;
  * the fact table: F1 recomputed from the store agrees with the report's verdict;
  * Fig. 7 (tau_c / tau_c(k = 0) for sigma_N = 20, 41.7, 65 MPa): the normal stresses differ at
    the smallest A' by more than three times the rate spread (the 41.7 MPa curve at 25 against
    50 1/s, from fig5-quick, whose runs at A' = 2 MPa and k = 0 are the same scenes), and agree
    within 5 % at A' = 1e5 MPa.

Development aid: HCA_SHEAR_SKIP_REPORT=1 skips the `hca report` step (for a run while the report's
shear sections are not written yet); by default it runs. The stores take about 80 s on 2 cores.

Run by ctest (tests/study/CMakeLists.txt) with HCA_BIN = the hca binary.
"""
import json
import os
import sqlite3
import sys

from study_util import ROOT, check, finish, run, workdir

STUDIES = {"fig5-quick": "fig5", "fig4-quick": "fig4", "fig7-quick": "fig7"}
SKIP_REPORT = os.environ.get("HCA_SHEAR_SKIP_REPORT", "") not in ("", "0")

# The rate collapse at equal A' (the gtest it replaces asked 1 % at A' = 200 MPa; measured at the
# former h = 2 GPa, 48 row spacings, 50 against 12.5 1/s: 0.56-0.96 %; at the identified interface,
# 32 row spacings, 50 against 25 1/s: tau_c 0.03-0.05 %, the first failure 0.03-0.05 %).
RATE_COLLAPSE = 0.012
# The issue's criteria: a Fig. 5a minimum is real when it is "deeper than three times the spread
# between the two rates at equal A'"; the same factor of 3 over the rate spread (the noise floor of
# these runs) is used for Fig. 5a's fall to small A' and for Fig. 7's separation of sigma_N at small A'.
NOISE_FACTOR = 3.0
# Fig. 7: the normalised curves "agree within 5% at A' = 1e5 MPa" (the issue's criterion).
FIG7_AGREE = 0.05
# Fig. 7: a floor for the rate spread, so the factor above still demands a separation when the two
# rates happen to agree to the last digit (1e-4 of the normalised tau_c, well below the ~0.2 %
# scatter of the peak between rates, docs/model.md "Rate").
SPREAD_FLOOR = 1e-4
# The second rate of fig5-quick: 25 1/s, two times slower (fig5-full has 12.5 1/s, four times): at
# the identified layer a 12.5 1/s run costs 4x a 50 1/s one, which took the test over CI's budget.
SLOW = 25.0
# Fig. 5b: the layer's rows, from each run's derived layout: 2 of the 33 rows at 32 row spacings.
LAYER_ROWS = 2
ROWS = 33


def results(db):
    """The results view as a list of dicts, ordered by point."""
    con = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
    cur = con.execute("SELECT * FROM results ORDER BY point")
    names = [d[0] for d in cur.description]
    out = [dict(zip(names, r)) for r in cur.fetchall()]
    con.close()
    return out


def need(rs, cols, study):
    missing = [c for c in cols if rs and c not in rs[0]]
    if not rs or missing:
        sys.exit(f"{study}: the results view lacks {missing or 'rows'}")


def profile(db, run_id, label):
    """(position, pore_pressure) of one profile, by position."""
    con = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
    out = con.execute("SELECT position, pore_pressure FROM profiles WHERE run_id = ? AND label = ? "
                      "ORDER BY position", (run_id, label)).fetchall()
    con.close()
    return out


def layer_rows(db, run_id):
    """(first row, rows) of the run's layer from its derived layout (runs.derived)."""
    con = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
    (d,) = con.execute("SELECT derived FROM runs WHERE run_id = ?", (run_id,)).fetchone()
    con.close()
    d = json.loads(d)
    return d["interface_first_row"], d["interface_rows"]


def line_fit(xs, ys):
    """Least-squares line: (slope, intercept, SSE)."""
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    b = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx
    a = my - b * mx
    return b, a, sum((y - a - b * x) ** 2 for x, y in zip(xs, ys))


def hinge(xs, ys):
    """The two-segment fit of sorted points: (split index, lower fit, upper fit), lowest total SSE."""
    best = None
    for k in range(2, len(xs) - 1):
        lo, hi = line_fit(xs[:k], ys[:k]), line_fit(xs[k:], ys[k:])
        if best is None or lo[2] + hi[2] < best[1][2] + best[2][2]:
            best = (k, lo, hi)
    return best


# fig7-quick's runs that are fig5-quick's (A' = 2 MPa and k = 0 at 41.7 MPa) and fig4-quick's
# (k = 0 at 20 MPa): the same resolved scenes, so `hca sweep --reuse` copies them (docs/sweep.md
# "Reusing runs"); the sweeps go in the order of STUDIES.
REUSE = {"fig7-quick": (["fig5-quick", "fig4-quick"], 3)}


def sweep_and_report(work, study):
    out = os.path.join(work, study)
    os.makedirs(out)
    db = os.path.join(out, "study.sqlite")
    sources, expect = REUSE.get(study, ([], 0))
    more = [a for s in sources for a in ("--reuse", os.path.join(work, s, "study.sqlite"))]
    p = run(["sweep", os.path.join("studies", f"{study}.toml"), "--jobs", "2", "--db", db] + more, ROOT,
            f"sweep {study}")
    if sources:
        got = sum(int(line.split()[3]) for line in p.stderr.splitlines() if line.startswith("hca sweep: reused "))
        check(got == expect, f"{study}: {got} runs reused from {', '.join(sources)} (expected {expect})")
    rs = results(db)
    bad = [(r["run_id"], r["status"], r.get("message")) for r in rs if r["status"] != "ok"]
    check(bool(rs) and not bad, f"{study}: all {len(rs)} runs ok" + (f" (not ok: {bad})" if bad else ""))
    if SKIP_REPORT:
        print(f"      {study}: report step skipped (HCA_SHEAR_SKIP_REPORT)")
        return db, rs
    run(["report", db], ROOT, f"report {study}")
    check(os.path.exists(os.path.join(out, "report.md")), f"{study}: report.md written beside the store")
    jpath = os.path.join(out, "report.json")
    if check(os.path.exists(jpath), f"{study}: report.json written beside the store"):
        sections = json.load(open(jpath)).get("sections")
        check(isinstance(sections, list) and STUDIES[study] in sections,
              f"{study}: report.json's sections {sections} name {STUDIES[study]}")
    return db, rs


def fig4(rs):
    need(rs, ["loading.normal_stress", "strength_Pa", "a_fluid_shear_Pa"], "fig4-quick")
    check(all(r["a_fluid_shear_Pa"] is None for r in rs), "fig4: every run k = 0 (a_fluid_shear_Pa NULL)")
    pts = sorted((r["loading.normal_stress"], r["strength_Pa"]) for r in rs)
    xs, ys = [p[0] for p in pts], [p[1] for p in pts]
    for x, y in pts:
        print(f"      sigma_N {x / 1e6:6.1f} MPa  tau_c {y / 1e6:7.3f} MPa")
    k, lo, hi = hinge(xs, ys)
    print(f"      hinge: split between sigma_N {xs[k - 1] / 1e6:g} and {xs[k] / 1e6:g} MPa; slope below {lo[0]:.4f}, "
          f"above {hi[0]:.4f} (ratio {hi[0] / lo[0] if lo[0] else float('inf'):.2f})")
    # At the identified interface (h = 0.3 GPa, Y0 = 13.56 MPa) the layer yields before it fails at
    # every sigma_N: one plastic branch, concave (measured here: slopes 3.62, 3.04, 2.57, 2.10, 1.60
    # from 2 to 80 MPa), the shape of the paper's eq. 14 with q < 1. (At the former h = 2 GPa there
    # were two branches, the plastic one 3.3 times steeper, which the test asked for then.)
    slopes = [(y1 - y0) / (x1 - x0) for x0, y0, x1, y1 in zip(xs, ys, xs[1:], ys[1:])]
    check(all(s > 0 for s in slopes), "fig4: tau_c rises strictly with sigma_N: slopes "
          + ", ".join(f"{s:.3f}" for s in slopes))
    check(all(b < a for a, b in zip(slopes, slopes[1:])), "fig4: one concave branch (every slope below the one "
          "before it)")


def fig5(db, rs):
    need(rs, ["loading.strain_rate", "a_shear", "undrained", "strength_Pa", "layer_pore_pressure_Pa",
              "pore_pressure_centre_at_peak_Pa"], "fig5-quick")
    if "loading.normal_stress" in rs[0]:
        rs = [r for r in rs if abs(r["loading.normal_stress"] - 41.7e6) < 1.0]
    rates = sorted({r["loading.strain_rate"] for r in rs}, reverse=True)
    check(rates == [50.0, SLOW], f"fig5: the rates are 50 and {SLOW:g} 1/s ({rates})")
    curve = {(r["loading.strain_rate"], r["a_shear"]): r for r in rs if not r["undrained"]}
    und = {r["loading.strain_rate"]: r for r in rs if r["undrained"]}
    a_vals = sorted({a for _, a in curve})
    for a in a_vals:
        print(f"      A' {a / 1e6:9.4g} MPa  " + "  ".join(
            f"{rt:g} 1/s: tau_c {curve[(rt, a)]['strength_Pa'] / 1e6:7.3f} MPa" for rt in rates))
    for rt in rates:
        if rt in und:
            print(f"      undrained (k = 0), {rt:g} 1/s: tau_c {und[rt]['strength_Pa'] / 1e6:7.3f} MPa")
    if not check(all((rt, a) in curve for rt in rates for a in a_vals) and len(a_vals) >= 3,
                 f"fig5: both rates at each of {len(a_vals)} values of A' (at least 3)"):
        return
    # 5a: the spread between rates at equal A', and the rate-averaged curve; the first failure's
    # too. (At 12.5 1/s the two rates parted at A' = 2 MPa on this coarse 2-row layer: the band ran
    # through at the first broken pair at 50 1/s, tau_c 168.2 MPa, and arrested at 12.5 1/s, 188.2
    # MPa, the first failures equal; at 96 row spacings they agree, 131.84 and 131.81 MPa; at 25 1/s
    # here too.)
    spreads, ff_spreads = {}, {}
    for a in a_vals:
        t50, t12 = curve[(50.0, a)]["strength_Pa"], curve[(SLOW, a)]["strength_Pa"]
        spreads[a] = abs(t50 - t12) / ((t50 + t12) / 2)
        f50, f12 = curve[(50.0, a)]["first_failure_stress_Pa"], curve[(SLOW, a)]["first_failure_stress_Pa"]
        ff_spreads[a] = abs(f50 - f12) / ((f50 + f12) / 2)
    spread = max(spreads.values())
    print(f"      rate spread |tau(50) - tau({SLOW:g})| / mean: " + ", ".join(
        f"{100 * s:.3f} %" for s in spreads.values()) + f"; max {100 * spread:.3f} %")
    print("      first failure's rate spread: " + ", ".join(f"{100 * s:.3f} %" for s in ff_spreads.values()))
    # The rate enters through A' alone (paper sec. 4): two rates at equal A' give tau_c and the first
    # failure within RATE_COLLAPSE at every A'.
    check(max(ff_spreads.values()) < RATE_COLLAPSE, f"fig5a: the first failure at 50 and {SLOW:g} 1/s agrees at every "
          f"A' within {100 * RATE_COLLAPSE:g} % (max {100 * max(ff_spreads.values()):.3f} %)")
    check(spread < RATE_COLLAPSE, f"fig5a: tau_c at 50 and {SLOW:g} 1/s agrees at every A' within "
          f"{100 * RATE_COLLAPSE:g} % (max {100 * spread:.3f} %)")
    mean = [sum(curve[(rt, a)]["strength_Pa"] for rt in rates) / len(rates) for a in a_vals]
    best = None
    for i in range(1, len(mean) - 1):
        depth = min(max(mean[:i]), max(mean[i + 1:])) - mean[i]
        if depth > 0 and (best is None or depth / mean[i] > best[1]):
            best = (i, depth / mean[i])
    if best is not None:
        i, rel = best
        print(f"      interior minimum at A' = {a_vals[i] / 1e6:g} MPa: depth {100 * rel:.3f} % of tau_c "
              f"({mean[i] / 1e6:.3f} MPa)")
        check(rel > NOISE_FACTOR * spread, f"fig5a: the interior minimum's depth {100 * rel:.3f} % > "
              f"{NOISE_FACTOR:g} x the rate spread {100 * spread:.3f} %")
    else:
        fall = (mean[-1] - mean[0]) / ((mean[-1] + mean[0]) / 2)
        print(f"      no interior minimum; tau_c from the smallest A' ({a_vals[0] / 1e6:g} MPa, {mean[0] / 1e6:.3f} MPa) "
              f"to the largest ({a_vals[-1] / 1e6:g} MPa, {mean[-1] / 1e6:.3f} MPa): {100 * fall:+.3f} %")
        check(fall > NOISE_FACTOR * spread, f"fig5a: no interior minimum, and tau_c at the smallest A' is below "
              f"that at the largest by {100 * fall:.3f} % > {NOISE_FACTOR:g} x the rate spread {100 * spread:.3f} %")
    # 5b: the layer's pore pressure at the peak, largest against smallest A', 50 1/s
    layer = {}
    for a in (a_vals[0], a_vals[-1]):
        r = curve[(50.0, a)]
        prof = profile(db, r["run_id"], "peak")
        if not check(prof, f"fig5b: run at A' = {a / 1e6:g} MPa has the profile 'peak'"):
            return
        first, n = layer_rows(db, r["run_id"])
        inside = [p[1] for p in prof[first:first + n]]  # the profile's rows by position are the lattice's rows
        check(len(inside) == LAYER_ROWS and len(prof) == ROWS, f"fig5b: the layer's {len(inside)} rows of "
              f"{len(prof)} (the run's derived layout: rows {first}-{first + n - 1}; expected {LAYER_ROWS} of {ROWS})")
        layer[a] = (sum(inside) / len(inside) if inside else float("nan"), r["pore_pressure_centre_at_peak_Pa"])
        print(f"      A' {a / 1e6:9.4g} MPa, 50 1/s, at the peak: layer pore pressure from the profile "
              f"{layer[a][0] / 1e6:.3f} MPa, outcome pore_pressure_centre_at_peak_Pa {layer[a][1] / 1e6:.3f} MPa "
              f"(layer_pore_pressure_Pa, end of stage 1: {r['layer_pore_pressure_Pa'] / 1e6:.3f} MPa)")
    lo_a, hi_a = a_vals[0], a_vals[-1]
    check(layer[hi_a][0] < layer[lo_a][0], f"fig5b: profile: the layer's pore pressure at A' = {hi_a / 1e6:g} MPa "
          f"({layer[hi_a][0] / 1e6:.3f} MPa) below that at {lo_a / 1e6:g} MPa ({layer[lo_a][0] / 1e6:.3f} MPa)")
    check(layer[hi_a][1] < layer[lo_a][1], f"fig5b: outcome: pore_pressure_centre_at_peak_Pa at A' = {hi_a / 1e6:g} MPa "
          f"({layer[hi_a][1] / 1e6:.3f} MPa) below that at {lo_a / 1e6:g} MPa ({layer[lo_a][1] / 1e6:.3f} MPa)")


def normalised(rs):
    """(sigma_N, rate, A') -> tau_c / tau_c(k = 0) of the same sigma_N and rate; sigma_N 41.7 MPa where
    the study does not vary it (fig5-quick)."""
    sn = lambda r: r.get("loading.normal_stress", 41.7e6)
    und = {(sn(r), r["loading.strain_rate"]): r["strength_Pa"] for r in rs if r["undrained"]}
    return und, {(sn(r), r["loading.strain_rate"], r["a_shear"]): r["strength_Pa"] / und[(sn(r), r["loading.strain_rate"])]
                 for r in rs if not r["undrained"] and (sn(r), r["loading.strain_rate"]) in und}


def fig7(rs, rs5):
    need(rs, ["loading.normal_stress", "loading.strain_rate", "a_shear", "undrained", "strength_Pa"], "fig7-quick")
    und, norm = normalised(rs)
    curves = sorted({(r["loading.normal_stress"], r["loading.strain_rate"]) for r in rs if not r["undrained"]})
    missing = [c for c in curves if c not in und]
    if not check(not missing, f"fig7: an undrained run for each curve (sigma_N, rate){f' (missing: {missing})' if missing else ''}"):
        return
    a_vals = sorted({k[2] for k in norm})
    for sn, rt in curves:
        print(f"      sigma_N {sn / 1e6:5.1f} MPa, {rt:5g} 1/s: tau_c(k = 0) {und[(sn, rt)] / 1e6:7.3f} MPa; "
              + ", ".join(f"A' {a / 1e6:g} MPa: {norm[(sn, rt, a)]:.4f}" for a in a_vals if (sn, rt, a) in norm))
    want = [(20e6, 50.0), (41.7e6, 50.0), (65e6, 50.0)]
    if not check(curves == want and all(c + (a,) in norm for c in curves for a in a_vals) and len(a_vals) >= 2,
                 f"fig7: the 3 curves {want} at each A' {a_vals}"):
        return
    # The noise floor: the 41.7 MPa curve at 25 against 50 1/s, normalised the same way, from
    # fig5-quick (its runs at A' = 2 MPa and k = 0 are fig7-quick's scenes at the two rates).
    _, norm5 = normalised(rs5)
    a5 = sorted({k[2] for k in norm5 if (41.7e6, SLOW, k[2]) in norm5 and (41.7e6, 50.0, k[2]) in norm5})
    if not check(a_vals[0] in a5, f"fig7: fig5-quick has both rates at A' = {a_vals[0] / 1e6:g} MPa (the noise floor)"):
        return
    check(abs(norm5[(41.7e6, 50.0, a_vals[0])] - norm[(41.7e6, 50.0, a_vals[0])]) < 1e-12,
          "fig7: fig5-quick's 41.7 MPa, 50 1/s point at the smallest A' is fig7-quick's (same scene)")
    spreads = [abs(norm5[(41.7e6, 50.0, a)] - norm5[(41.7e6, SLOW, a)]) for a in a5]
    spread = max(spreads)
    floor = max(spread, SPREAD_FLOOR)
    print(f"      rate spread at 41.7 MPa |norm(50) - norm({SLOW:g})| (fig5-quick): " + ", ".join(
        f"A' {a / 1e6:g} MPa: {s:.5f}" for a, s in zip(a5, spreads)) + f"; max {spread:.5f}")
    small = [norm[(sn, 50.0, a_vals[0])] for sn in (20e6, 41.7e6, 65e6)]
    sep = max(small) - min(small)
    check(sep > NOISE_FACTOR * floor, f"fig7: at A' = {a_vals[0] / 1e6:g} MPa the normalised tau_c of the three "
          f"sigma_N at 50 1/s differ by {sep:.4f} > {NOISE_FACTOR:g} x the rate spread {floor:.5f}")
    big = [v for k, v in norm.items() if abs(k[2] - 1e11) < 1.0]
    if check(len(big) == 3, "fig7: the 3 curves at A' = 1e5 MPa"):
        agree = max(big) / min(big) - 1
        check(agree < FIG7_AGREE, f"fig7: at A' = 1e5 MPa the normalised tau_c agree within {100 * FIG7_AGREE:g} % "
              f"(max/min - 1 = {100 * agree:.3f} %)")


def fact_f1(work, rs):
    """One verdict of the fact table (docs/results.md, "Verdict rules") recomputed from the store:
    F1 holds when at every k = 0 run at sigma_N = 41.7 MPa (waterproof surfaces) the layer centre's
    pore pressure at the peak is at most report.json's `zero` threshold (5 %, unless the noise
    measure widened it) of its stage-2 start. The report's verdict must be the same."""
    if SKIP_REPORT:
        return
    rep = json.load(open(os.path.join(work, "fig5-quick", "report.json")))
    facts = rep.get("facts", {})
    settings = facts.get("settings", {})
    if not check(len(settings) == 1 and "thresholds" in facts, f"fig5: the fact table has one setting ({list(settings)})"):
        return
    said = next(iter(settings.values()))["facts"]["F1"]["verdict"]
    zero = facts["thresholds"]["zero"]
    k0 = [r for r in rs if r["undrained"]]
    ratios = [r["layer_centre_pore_pressure_at_peak_Pa"] / r["layer_centre_pore_pressure_stage2_start_Pa"] for r in k0]
    ours = "holds" if k0 and all(q <= zero for q in ratios) else "fails"
    check(said == ours, f"fig5: F1 from the store ({', '.join(f'{100 * q:.2f} %' for q in ratios)} of the stage-2 start, "
          f"threshold {100 * zero:.3g} %): {ours}; the report says {said}")


def main():
    work = workdir("shear-quick")
    stores = {s: sweep_and_report(work, s) for s in STUDIES}
    fig4(stores["fig4-quick"][1])
    fig5(*stores["fig5-quick"])
    fact_f1(work, stores["fig5-quick"][1])
    fig7(stores["fig7-quick"][1], stores["fig5-quick"][1])
    finish(work)


if __name__ == "__main__":
    main()
