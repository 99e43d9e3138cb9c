"""Bad calibration input stops before any run with exit code 2 and a message naming the file, the
key, the value and what is allowed."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from calibtest import SCENE, expect, finish, hca, workdir  # noqa: E402

d = workdir("bad")
good_csv = os.path.join(d, "data.csv")
with open(good_csv, "w") as f:
    f.write("loading.strain_rate,strength_Pa,sigma_Pa\n100,6.5e7,6.5e5\n200,6.4e7,6.4e5\n")


def case(name, params, data=good_csv, want=()):
    path = os.path.join(d, f"{name}.toml")
    with open(path, "w") as f:
        f.write(f'base = "{SCENE}"\n[calibrate]\nname = "{name}"\ndata = "{data}"\noutcome = "strength_Pa"\n'
                f'sigma = "sigma_Pa"\nbudget = 50\n{params}')
    p = hca("calibrate", path, "--db", os.path.join(d, name, "study.sqlite"), "--no-plot", check=False)
    msg = p.stderr
    print(f"--- {name}: rc {p.returncode}\n{msg.strip()}")
    expect(p.returncode == 2, f"{name}: exit code 2", p)
    expect(path in msg or (data in msg), f"{name}: the message names the file")
    for w in want:
        expect(w in msg, f"{name}: the message says {w!r}")
    expect(not os.path.exists(os.path.join(d, name, "study.sqlite")), f"{name}: nothing was run or stored")


P_OK = '[[parameter]]\nkey = "solid.compressive_strength"\nstart = 60e6\nbounds = [30e6, 150e6]\n'
case("not_a_key", '[[parameter]]\nkey = "solid.compressive_strenght"\nstart = 60e6\nbounds = [30e6, 150e6]\n',
     want=("parameter.key", "solid.compressive_strenght", "not a scene key", "hca params"))
case("start_outside", '[[parameter]]\nkey = "solid.compressive_strength"\nstart = 20e6\nbounds = [30e6, 150e6]\n',
     want=("solid.compressive_strength: start", "2e+07", "outside the bounds", "[3e+07, 1.5e+08]"))
bad_col = os.path.join(d, "badcol.csv")
with open(bad_col, "w") as f:
    f.write("loading.strain_rat,strength_Pa,sigma_Pa\n100,6.5e7,6.5e5\n")
case("column_names_nothing", P_OK, data=bad_col,
     want=("loading.strain_rat", "names nothing", ":1:1"))
empty = os.path.join(d, "empty.csv")
with open(empty, "w") as f:
    f.write("loading.strain_rate,strength_Pa,sigma_Pa\n")
case("empty_table", P_OK, data=empty, want=("the data table is empty",))
case("bounds_outside_range", '[[parameter]]\nkey = "solid.pore_pressure_factor"\nstart = 0.5\nbounds = [0.1, 2.0]\n',
     want=("solid.pore_pressure_factor: bounds", "allowed range"))
finish()
