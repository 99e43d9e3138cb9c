#!/usr/bin/env python3
"""The paper's shear facts side by side for two interface layers, from the committed reports.

Each fact is read from the report.json of the study that tests it (`hca report` writes its fact
table under "facts"): F1-F6 and S2 from fig5-full, S1 from fig4-full, S3 and S5 from fig7a-full,
S4 from fig7b-full. The identified layer's reports are results/<study>/, the former layer's
(h = 2 GPa, Y0 = 21.7 MPa) results/<study>-h2GPa/. A study not computed yet is said so.

    /usr/bin/python3 scripts/fact_table.py            # Markdown on stdout (docs/results.md)
"""
import json
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SOURCE = {"F1": "fig5-full", "F2": "fig5-full", "F3": "fig5-full", "F4": "fig5-full", "F5": "fig5-full",
          "F6": "fig5-full", "S1": "fig4-full", "S2": "fig5-full", "S3": "fig7a-full", "S4": "fig7b-full",
          "S5": "fig7a-full"}
LAYERS = [("", "identified: h = 0.3 GPa, Y0 = 13.56 MPa (the default)"),
          ("-h2GPa", "former: h = 2 GPa, Y0 = 21.7 MPa")]


def facts(folder):
    path = os.path.join(ROOT, "results", folder, "report.json")
    if not os.path.exists(path):
        return None
    settings = json.load(open(path)).get("facts", {}).get("settings", {})
    if len(settings) != 1:
        return None
    return next(iter(settings.values()))["facts"]


def cell(fs, fact, study):
    if fs is None:
        return f"not computed yet (`{study}`)"
    f = fs.get(fact)
    if f is None:
        return "–"
    return f"**{f['verdict']}**: {f['measured']}"


def main():
    rows = [[fact] + [cell(facts(study + suffix), fact, study + suffix) for suffix, _ in LAYERS]
            for fact, study in SOURCE.items()]
    out = ["| fact | from | " + " | ".join(name for _, name in LAYERS) + " |", "|---|---|---|---|"]
    for fact, *cells in rows:
        out.append(f"| {fact} | `{SOURCE[fact]}` | " + " | ".join(c.replace("|", "/") for c in cells) + " |")
    print("\n".join(out))


if __name__ == "__main__":
    sys.exit(main())
