"""[derive] expressions through the real binary: dotted names evaluate to the right number (shown by
--dry-run), and a bad expression exits 2 naming file:line:column of the offending character."""
import os
import re
import sys

import sweeptest as T

work = T.workdir("derive")
failures = 0


def check(ok, what):
    global failures
    print(("ok: " if ok else "FAIL: ") + what)
    failures += 0 if ok else 1


EXPR = "loading.strain_rate * 1e-3 * solid.porosity * sample.width^2 / (4 * a_fluid)"
study = T.write_study(os.path.join(work, "good.toml"), f'''
[variables]
a_fluid = "A_fluid (Pa)"
[[factor]]
kind = "grid"
key = "loading.strain_rate"
values = [50, 200]
[[factor]]
kind = "grid"
key = "a_fluid"
values = [1e6]
[derive]
"solid.permeability" = "{EXPR}"
"sample.element_size" = "sample.width / 8"
''')
p = T.hca("sweep", study, "--dry-run", "--db", os.path.join(work, "good.d", "s.sqlite"), cwd=work)
got = [float(v) for v in re.findall(r"solid\.permeability=(\S+)", p.stdout)]
want = [rate * 1e-3 * 0.1 * 0.01**2 / (4 * 1e6) for rate in (50, 200)]  # porosity default 0.1
check(len(got) == 2 and all(abs(g - w) <= 1e-12 * w for g, w in zip(got, want)),
      f"dotted names: solid.permeability = {got} (want {want})")
el = [float(v) for v in re.findall(r"sample\.element_size=(\S+)", p.stdout)]
check(el == [0.01 / 8] * 2, f"sample.element_size = {el}")


def bad(name, expr, needle, at):
    """A study whose [derive] line 3 holds `expr`; the error must point at character `at`."""
    path = T.write_study(os.path.join(work, name + ".toml"),
                         f'[derive]\n"sample.element_size" = "{expr}"\n')
    line = open(path).read().splitlines()[2]
    col = line.index('= "') + 3 + at + 1  # 1-based column of character `at` of the expression
    db = os.path.join(work, name + ".d", "s.sqlite")
    for args in (["--dry-run"], []):
        p = T.hca("sweep", path, "--db", db, *args, check=False, cwd=work)
        where = f"{path}:3:{col}:"
        check(p.returncode == 2 and where in p.stderr and needle in p.stderr
              and not os.path.exists(os.path.dirname(db)),
              f"{name} {' '.join(args)}: rc={p.returncode}, want '{needle}' at '{where}'; "
              f"stderr: {p.stderr.strip()}")


bad("unknown-name", "sample.width / 10 + 0 * sample.widht", "unknown name 'sample.widht'", 24)
bad("syntax-paren", "sample.width * (2 + ) / 20", "unexpected ')'", 20)
bad("syntax-eof", "sample.width / (10", "expected ')'", 18)
bad("unknown-function", "sample.width / ceil(10.2)", "unknown function 'ceil'", 15)
bad("not-in-grammar", "sample.width / 10 > 0", "unexpected '>'", 18)

if failures:
    sys.exit(1)
print("derive expressions: values and error places as expected")
