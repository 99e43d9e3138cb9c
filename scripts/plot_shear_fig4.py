"""Fig. 4 check: tau_c (and the first failure) against sigma_N from a results CSV of
studies/shear-fig4-check.toml (`hca export`), with the continuum limit of model.md sec. 11c
items 16-17 (h = 2 GPa) for comparison.
   /usr/bin/python3 scripts/plot_shear_fig4.py results/shear-fig4-check/results.csv OUT.png"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

rows = [r for r in csv.DictReader(open(sys.argv[1])) if r["status"] == "ok"]
rows.sort(key=lambda r: float(r["loading.normal_stress"]))
sn = [float(r["loading.normal_stress"]) / 1e6 for r in rows]
tau = [float(r["strength_Pa"]) / 1e6 for r in rows]
ff = [float(r["first_failure_stress_Pa"]) / 1e6 for r in rows]
cont_sn = [2, 5, 10, 20, 41.7, 62.5, 80]
cont_tau = [20.8, 21.6, 22.9, 28.1, 47.7, 66.7, 82.7]
fig, ax = plt.subplots(figsize=(6.4, 4.4))
ax.plot(sn, tau, "o-", color="C0", label=r"engine: $\tau_c$ (peak shear stress)")
ax.plot(sn, ff, "s", mfc="none", color="C0", label="engine: first pair failure")
ax.plot(cont_sn, cont_tau, "x--", color="C3", label="continuum limit (model.md 11c), h = 2 GPa")
ax.set_xlabel(r"normal stress $\sigma_N$ [MPa]")
ax.set_ylabel(r"shear strength $\tau_c$ [MPa]")
ax.set_title("Fig. 4 check: k = 0, b = 1, biot rule, L0/L = 0.052, 50 1/s", fontsize=10)
ax.annotate("brittle branch:\nfailure before yield", (1, 31), fontsize=8)
ax.annotate("plastic branch:\nyield, dilatancy strengthening", (45, 32), fontsize=8)
ax.grid(alpha=0.3)
ax.legend(fontsize=8, loc="upper left")
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=130)
print("wrote", sys.argv[2])
