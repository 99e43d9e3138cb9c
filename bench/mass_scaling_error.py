#!/usr/bin/env python3
"""What the mass scaling of studies/fig1X-fast.toml costs, point by point.

The fast study is the full study's design (same rates, A_fluid and numerics) with the rows slower
than 25 1/s mass-scaled to the inertia of 25 1/s. Both stores are read through `hca export`; each
point of the fast study is matched to the full study's point of the same rate and A_fluid, and
the difference of the first-failure stress and of the peak is given as a fraction of the panel's
transition sigma_max - sigma_min (the full study's 25 1/s row: its smallest-A value minus its
largest-A value). Writes a markdown table to stdout (docs/benchmarks.md quotes it).
Usage: /usr/bin/python3 bench/mass_scaling_error.py studies/fig1a-full.toml studies/fig1a-fast.toml \
           [studies/fig1b-full.toml studies/fig1b-fast.toml ...] [--hca build/app/hca]
"""
import argparse, sys

from error_front import QUANTITIES, load  # the store through `hca export`; the two outcomes


def points(study, hca):
    rows = load(study, hca)[1]  # every row, to refuse a store with runs not ok
    bad = [r["run_id"] for r in rows if r.get("status") != "ok"]
    if bad:
        sys.exit(f"{study}: {len(bad)} runs not ok ({', '.join(bad[:3])}...): sweep it first")
    return {(float(r["loading.strain_rate"]), float(r["a_fluid"])): r for r in rows}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("studies", nargs="+", help="pairs: FULL.toml FAST.toml")
    ap.add_argument("--hca", default="build/app/hca")
    a = ap.parse_args()
    if len(a.studies) % 2:
        sys.exit("give the studies in pairs: FULL.toml FAST.toml")
    print("| study pair | rate (1/s) | points | transition of the peak (MPa) | worst first-failure difference | "
          "worst peak difference |")
    print("|---|---|---|---|---|---|")
    for full_toml, fast_toml in zip(a.studies[::2], a.studies[1::2]):
        full, fast = points(full_toml, a.hca), points(fast_toml, a.hca)
        if set(full) != set(fast):
            sys.exit(f"{full_toml} and {fast_toml} do not have the same (rate, A_fluid) points")
        rates = sorted({k[0] for k in full})
        fastest = [k for k in full if k[0] == rates[-1]]
        lo, hi = min(fastest, key=lambda k: k[1]), max(fastest, key=lambda k: k[1])
        for rate in rates:
            keys = [k for k in full if k[0] == rate]
            cells = []
            for q, _ in QUANTITIES:
                step = float(full[lo][q]) - float(full[hi][q])
                worst = max(keys, key=lambda k: abs(float(fast[k][q]) - float(full[k][q])))
                d = (float(fast[worst][q]) - float(full[worst][q])) / step
                cells.append(f"{100 * d:+.2f} % (A = {worst[1]:.3g} Pa)")
            step_mpa = (float(full[lo]["strength_Pa"]) - float(full[hi]["strength_Pa"])) / 1e6
            name = f"{full_toml.split('/')[-1]} / {fast_toml.split('/')[-1]}"
            print(f"| {name} | {rate:g} | {len(keys)} | {step_mpa:.2f} | {cells[0]} | {cells[1]} |")


if __name__ == "__main__":
    main()
