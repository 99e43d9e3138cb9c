"""`hca run --fields`: a single run writes its element fields (HDF5 + XDMF, the layout of a sweep's
fields files) with snapshots at the requested strains, at the peak and at the end; on a terminal a
long run shows a progress line, which -q silences; bad options exit 2."""
import os
import pty
import subprocess
import sys
import xml.etree.ElementTree as ET

import sweeptest as T

try:
    import h5py
except ImportError:
    print("h5py missing: skipped")
    sys.exit(77)

work = T.workdir("run-fields")
scene = os.path.join(T.DATA, "tiny-scene.toml")
out = os.path.join(work, "run")
p = T.hca("run", scene, "--out", out, "--fields", "--snapshot-strains", "0.001,0.002", "-q")
assert "fields.h5" in p.stdout, p.stdout
h5 = os.path.join(out, "fields.h5")
with h5py.File(h5, "r") as f:
    labels = [f["snapshots"][s].attrs["label"].decode() for s in sorted(f["snapshots"])]
    assert labels == ["strain_0.001", "strain_0.002", "peak", "end"], labels
    strains = [float(f["snapshots"][s].attrs["axial_strain"]) for s in sorted(f["snapshots"])]
    assert strains == sorted(strains), strains
    peak = f["snapshots"][sorted(f["snapshots"])[2]]
    assert peak["damage"][:].max() > 0  # just past the peak: pairs have broken
    assert f.attrs["run_id"].decode() == __import__("json").load(open(os.path.join(out, "summary.json")))["run_id"]
    import json
    summary = json.load(open(os.path.join(out, "summary.json")))
    eps_peak = summary["outcomes"]["strain_at_peak"]
    assert abs(strains[2] - eps_peak) < 0.02 * eps_peak, (strains[2], eps_peak)
grids = ET.parse(os.path.join(out, "fields.xmf")).getroot().findall("Domain/Grid/Grid")
assert len(grids) == 4

# without --fields: no fields file
out2 = os.path.join(work, "plain")
T.hca("run", scene, "--out", out2, "-q")
assert not os.path.exists(os.path.join(out2, "fields.h5"))

# bad options: exit 2 with a message
for args, what in ((["--snapshot-strains", "0.002,0.001", "--fields"], "ascending"),
                   (["--snapshot-strains", "0.001"], "--fields"),
                   (["--out", ""], "empty output directory")):
    p = T.hca("run", scene, *args, check=False)
    assert p.returncode == 2 and what in p.stderr, (args, p.returncode, p.stderr)


# progress line on a terminal (a pseudo-terminal), silenced by -q
def on_tty(extra):
    pid, fd = pty.fork()
    if pid == 0:
        os.execv(T.HCA, [T.HCA, "run", scene, "--out", os.path.join(work, "tty"),
                         "--set", "loading.strain_rate=2", *extra])
    data = b""
    while True:
        try:
            chunk = os.read(fd, 4096)
        except OSError:
            break
        if not chunk:
            break
        data += chunk
    _, status = os.waitpid(pid, 0)
    assert os.waitstatus_to_exitcode(status) == 0
    return data.decode(errors="replace")


text = on_tty([])
assert "steps/s" in text and "ETA" in text, text[-500:]
quiet = on_tty(["-q"])
assert "steps/s  ETA" not in quiet and "status ok" in quiet, quiet[-500:]
print("ok")
