#!/usr/bin/env python3
"""A measured-like table from a study store: chosen columns of its results view, the outcome
with seeded Gaussian noise, and a sigma column (the noise level times the exact value).

usage: noisy_table.py STORE.sqlite OUT.csv --conditions a,b --outcome strength_Pa
                      [--noise 0.01] [--seed 1] [--sigma sigma_Pa]

Only runs with status "ok" are used. It makes the data of a calibration from the engine itself
at known parameters (studies/calibrate-example-truth.toml; docs/calibrate.md).
"""
import argparse
import csv
import random
import sqlite3
import sys


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("store")
    ap.add_argument("out")
    ap.add_argument("--conditions", required=True)
    ap.add_argument("--outcome", required=True)
    ap.add_argument("--noise", type=float, default=0.01)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--sigma", default="")
    a = ap.parse_args()
    conds = [c for c in a.conditions.split(",") if c]
    sigma = a.sigma or (a.outcome.rsplit("_", 1)[0] + "_sigma_" + a.outcome.rsplit("_", 1)[1]
                        if "_" in a.outcome else "sigma")
    con = sqlite3.connect(f"file:{a.store}?mode=ro", uri=True)
    cols = ", ".join(f'"{c}"' for c in conds + [a.outcome])
    rows = con.execute(f"SELECT {cols} FROM results WHERE status = 'ok' ORDER BY point").fetchall()
    con.close()
    if not rows:
        sys.exit(f"noisy_table.py: {a.store}: no finished runs")
    rng = random.Random(a.seed)
    with open(a.out, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(conds + [a.outcome, sigma])
        for r in rows:
            y = r[-1]
            w.writerow([repr(v) for v in r[:-1]] + [repr(y * (1 + a.noise * rng.gauss(0, 1))), repr(a.noise * y)])
    print(f"noisy_table.py: wrote {a.out}: {len(rows)} rows, {100 * a.noise:g}% noise, seed {a.seed}")


if __name__ == "__main__":
    main()
