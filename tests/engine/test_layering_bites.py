#!/usr/bin/env python3
"""check_layering.py finds what it is for: on a scratch copy of engine/, fit/, app/ and laws-common/
each planted violation is reported (and a commented-out include is not).

  test_layering_bites.py [ROOT]
"""
import contextlib
import io
import os
import shutil
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import check_layering  # noqa: E402

# (file, planted line, extra argument, what the finding must say; None: no finding)
CASES = [
    ("engine/run.cpp", '#include "fit/laws.hpp"', None, 'engine: includes "fit/laws.hpp"'),
    ("engine/protocols/shear.cpp", '#include "../../sweep/store.hpp"', None, "engine: includes"),
    ("engine/scene.cpp", "#include <app/report.hpp>", None, "engine: includes"),
    ("engine/run.cpp", '#include "calib/optimize.hpp"', None, "engine: includes"),
    ("engine/run.cpp", '// #include "fit/laws.hpp"', None, None),
    ("fit/laws.cpp", '#include "engine/scene.hpp"', None, 'fit: includes "engine/scene.hpp"'),
    ("fit/table.cpp", '#include "../app/report.hpp"', None, "fit: includes"),
    ("fit/solver.hpp", '#include "sweep/store.hpp"', None, "fit: includes"),
    ("fit/eq15.cpp", '#include "calib/optimize.hpp"', None, "fit: includes"),
    ("engine/laws/drucker_prager.hpp", '#include "engine/material.hpp"', None, "laws: includes"),
    ("engine/laws/pair_elastic.hpp", '#include "../material.hpp"', None, "laws: includes"),
    ("laws-common/hca/laws_common/c_solid.hpp", "double of(const Material& m);", None, "laws: names Material"),
    ("engine/laws/pair_elastic.hpp", "// built from a Material's fields", None, None),
    ("app/hca.cpp", 'const char* q = "SELECT run_id FROM runs";', "--app-sql", "app-sql: SQL SELECT"),
    ("app/hca.cpp", 'const char* q = R"(CREATE TABLE t (x))";', "--app-sql", "app-sql: SQL CREATE"),
    ("app/hca.cpp", "void g(sweep::Stmt& s);", "--app-sql", "app-sql: uses Stmt"),
    ("app/hca.cpp", "#include <sqlite3.h>", "--app-sql", 'app-sql: includes "sqlite3.h"'),
    # without the flag: found since CHECK_APP_SQL is switched on
    ("app/hca.cpp", 'const char* q = "SELECT run_id FROM runs";', None,
     "app-sql: SQL SELECT" if check_layering.CHECK_APP_SQL else None),
    # a scene kind's vocabulary outside its protocol files
    ("engine/scene.cpp", 'const bool s = kind == "shear";', None, 'kinds: a string literal names the scene kind "shear"'),
    ("sweep/runner.cpp", 'const char* q = "WHERE kind = \'uniaxial\'";', None, "kinds: a string literal names the scene kind"),
    ("calib/report.cpp", 'const char* s = "stage1_failure";', None, 'kinds: a string literal names the kind status "stage1_failure"'),
    ("sweep/merge.cpp", 'const char* q = "WHEN \'stage1_failure\' THEN 2";', None, "kinds: a string literal names the kind status"),
    ("sweep/task.hpp", '// a "shear" run, or stage1_failure', None, None),
    ("engine/protocols/shear.cpp", 'const char* k = "shear";', None, None),
    ("engine/scene.cpp", 'const char* doc = "the shear scene";', None, None),
]


def run(root, extra):
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        rc = check_layering.main([root] + ([extra] if extra else []))
    return rc, out.getvalue()


def main(argv):
    root = os.path.abspath(argv[0] if argv else os.path.join(os.path.dirname(__file__), "..", ".."))
    tmp = tempfile.mkdtemp(prefix="layering-")
    fail = 0
    try:
        for folder in ("engine", "fit", "app", "laws-common", "sweep", "calib"):
            shutil.copytree(os.path.join(root, folder), os.path.join(tmp, folder))
        rc, out = run(tmp, None)
        if rc != 0:
            print(f"FAIL: the unplanted copy has findings:\n{out}")
            return 1
        for rel, line, extra, want in CASES:
            path = os.path.join(tmp, rel)
            original = open(path, encoding="utf-8").read()
            planted = original.rstrip("\n") + "\n" + line + "\n"
            lineno = planted.count("\n")
            open(path, "w", encoding="utf-8").write(planted)
            rc, out = run(tmp, extra)
            open(path, "w", encoding="utf-8").write(original)
            hit = [f for f in out.splitlines() if f.startswith(f"{rel}:{lineno}: ")]
            if want is None:
                ok = not hit
            else:
                ok = rc == 1 and any(want in f for f in hit)
            print(f"{'ok' if ok else 'FAIL'}: {rel} + {line!r}{' ' + extra if extra else ''} -> "
                  f"{hit[0] if hit else 'no finding'}")
            fail |= not ok
    finally:
        shutil.rmtree(tmp)
    return 1 if fail else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
