"""The data behind Fig. 2 (docs/results.md): studies/fig2-quick.toml end to end, and the ranking of
the forms of C_solid on the committed results of studies/fig2-full.toml.

1. Sweeps studies/fig2-quick.toml (4 materials of the full study's ranges x 5 values of A_fluid,
   W/d = 10, 20 runs) into a scratch folder and checks, per material:
     * every run ends ok (the gain guard of the scene's closure lets each material run);
     * strength falls from near its drained plateau to near its undrained one: the peak at
       A = 1e4 Pa within 3 % of sigma_c (the dry strength) and the first failure at 1e10 Pa within
       3 % of eq. 11 (W/d = 10: the drained rim one element wide is twice as wide as at W/d = 20;
       measured +0.47 % at most, and -2.85 % for the material with the largest step);
   then `hca fit STUDY --law c_solid` (three forms ranked, cross-validated) and `hca report STUDY`
   (the Fig. 2 section: the scores, the exponents with errors, the figures PNG + SVG).
2. On results/fig2-full/results.csv (committed with the study's report), `hca fit --law c_solid`:
   the data-driven form must beat both seed readings of eq. 12 on held-out materials for the peak
   normalised by eq. 11, or the committed report must say why not.

Run by ctest (tests/study/CMakeLists.txt) with HCA_BIN = the hca binary.
"""
import csv
import json
import os

from study_util import ROOT, check, finish, rows, run, workdir

QUICK = os.path.join(ROOT, "studies", "fig2-quick.toml")
FULL_CSV = os.path.join(ROOT, "results", "fig2-full", "results.csv")
FULL_REPORT = os.path.join(ROOT, "results", "fig2-full", "report.md")


def main():
    work = workdir("fig2-test")
    run(["sweep", QUICK, "--jobs", "2", "-q"], work, "sweep of studies/fig2-quick.toml (20 runs)")
    db = os.path.join(work, "results", "fig2-quick", "study.sqlite")
    mats = {}
    for status, msg, E, sc, b, a, s, ff, smin in rows(db, ["solid.young_modulus", "solid.compressive_strength",
                                                          "solid.pore_pressure_factor", "a_fluid", "strength_Pa",
                                                          "first_failure_stress_Pa", "sigma_min_eq11_Pa"]):
        check(status == "ok", f"run E = {E:.3g} Pa, A = {a:.3g} Pa finished ok ({status}: {msg})")
        mats.setdefault((E, sc, b), []).append((a, s, ff, smin))
    check(len(mats) == 4, f"4 materials in the store ({len(mats)})")
    for (E, sc, b), pts in mats.items():
        pts.sort()
        a_lo, s_lo = pts[0][0], pts[0][1]
        a_hi, ff_hi, smin = pts[-1][0], pts[-1][2], pts[-1][3]
        print(f"      E = {E / 1e9:5.1f} GPa, sigma_c = {sc / 1e6:6.1f} MPa, b = {b:.2f}: "
              + ", ".join(f"{p[1] / 1e6:.2f}" for p in pts) + f" MPa (eq. 11 {smin / 1e6:.2f} MPa)")
        check(abs(s_lo / sc - 1) <= 0.03, f"E = {E / 1e9:.1f} GPa: peak at A = {a_lo:.3g} Pa within 3 % of sigma_c "
              f"({100 * (s_lo / sc - 1):+.2f} %)")
        check(abs(ff_hi / smin - 1) <= 0.03, f"E = {E / 1e9:.1f} GPa: first failure at A = {a_hi:.3g} Pa within 3 % "
              f"of eq. 11 ({100 * (ff_hi / smin - 1):+.2f} %)")

    p = run(["fit", os.path.join(ROOT, "studies", "fig2-quick.toml"), "--law", "c_solid", "--json", "-"], work,
            "hca fit --law c_solid")
    j = json.loads(p.stdout)
    names = sorted(c["name"] for c in j["candidates"])
    check(names == ["alternative", "elast_strength", "power_law"], f"three forms ranked: {names}")
    check(all(c["cv_rms"] is not None and c["cv_rms"] >= 0 for c in j["candidates"]), "held-out residuals finite")
    pl = next(c for c in j["candidates"] if c["name"] == "power_law")
    total = sum(pl["exponents"][k] for k in ("young_modulus", "bulk_modulus", "fluid_bulk_modulus",
                                             "compressive_strength"))
    check(abs(total + 0.5) < 1e-12, f"the stress exponents of the fitted form sum to -1/2 ({total:+.15f})")

    run(["report", os.path.join(ROOT, "studies", "fig2-quick.toml")], work, "hca report")
    rdir = os.path.join(work, "results", "fig2-quick")
    md = open(os.path.join(rdir, "report.md")).read()
    check("## Fig. 2" in md, "report.md has the Fig. 2 section")
    check("### Exponents of the data-driven form" in md, "report.md has the fitted exponents")
    for f in ("fig2-quick.png", "fig2-quick.svg", "fig2-quick-first-failure.png"):
        path = os.path.join(rdir, f)
        check(os.path.exists(path) and os.path.getsize(path) > 1000, f"report figure {f} written")

    # the committed full study
    if check(os.path.exists(FULL_CSV), f"committed {os.path.relpath(FULL_CSV, ROOT)}"):
        statuses = [r["status"] for r in csv.DictReader(open(FULL_CSV))]
        check(len(statuses) == 288 and set(statuses) == {"ok"}, f"its 288 runs all ended ok ({len(statuses)} rows, "
              f"statuses {sorted(set(statuses))})")
        p = run(["fit", "--data", FULL_CSV, "--law", "c_solid", "--json", "-"], work, "c_solid on fig2-full")
        j = json.loads(p.stdout)
        by = {c["name"]: c for c in j["candidates"]}
        cv = {k: v["cv_rms"] for k, v in by.items()}
        print(f"      fig2-full held-out rms: {cv}; best {j['best']}")
        beats = cv["power_law"] < min(cv["elast_strength"], cv["alternative"])
        if not beats:
            report = open(FULL_REPORT).read() if os.path.exists(FULL_REPORT) else ""
            check("does **not** beat" in report, "the data-driven form does not beat the seed readings on held-out "
                  "materials, and the committed report says so")
        else:
            check(beats, f"the data-driven form beats both seed readings on held-out materials "
                  f"({cv['power_law']:.4f} < {min(cv['elast_strength'], cv['alternative']):.4f})")
    finish(work)


if __name__ == "__main__":
    main()
