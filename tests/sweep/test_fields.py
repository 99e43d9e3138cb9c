"""The HDF5 file of a finished run opens with h5py and has the documented layout; its XDMF sidecar
parses with xml.etree and points at datasets that exist with the stated dimensions."""
import os
import sys
import xml.etree.ElementTree as ET

import sweeptest as T

try:
    import h5py
except ImportError:
    print("h5py missing: skipped")
    sys.exit(77)

work = T.workdir("fields")
study = T.write_study(os.path.join(work, "h.toml"), """
[study]
name = "fields"
snapshot_strains = [0.001, 0.002, 0.003]
[[factor]]
kind = "grid"
key = "loading.strain_rate"
values = [100]
""")
db = os.path.join(work, "res", "study.sqlite")
T.hca("sweep", study, "--db", db)
(run_id, rel), = T.query(db, "SELECT run_id, fields_file FROM runs")
h5 = os.path.join(work, "res", rel)
assert rel == f"fields/{run_id}.h5" and os.path.exists(h5)
assert not any(f.endswith(".tmp") for f in os.listdir(os.path.dirname(h5)))
with h5py.File(h5, "r") as f:
    assert f.attrs["format"] == b"hca-fields-1" and f.attrs["run_id"].decode() == run_id
    snaps = sorted(f["snapshots"])
    assert snaps == ["0000", "0001", "0002", "0003"], snaps  # 3 strains + end
    times = []
    for s in snaps:
        g = f["snapshots"][s]
        n = int(g.attrs["count"])
        assert g["xy"].shape == (n, 2) and n == 241
        for name in ("radius", "vx", "vy", "sxx", "syy", "sxy", "damage", "vertex"):
            assert g[name].shape == (n,), name
        assert abs(g["radius"][0] - 0.0005) < 1e-15
        assert 0 <= g["damage"][:].min() and g["damage"][:].max() <= 1
        times.append(float(g.attrs["time_s"]))
    assert times == sorted(times)
    labels = [f["snapshots"][s].attrs["label"].decode() for s in snaps]
    assert labels[-1] == "end" and labels[0] == "strain_0.001", labels
    assert f["snapshots/0003/damage"][:].max() > 0  # the sample broke by the end
    profiles = sorted(f["profiles"])
    assert profiles, "no probe profile"
    peak = f["profiles"][profiles[-1]]
    assert peak.attrs["label"].decode() == "peak"
    m = peak["x"].shape[0]
    assert m > 2 and peak["pore_pressure"].shape == (m,) and peak["sigma_mean"].shape == (m,)
    assert peak["sigma_mean"][:].mean() < 0  # compressed at the peak
    root = ET.parse(h5[:-3] + ".xmf").getroot()
    coll = root.find("Domain/Grid")
    assert coll.get("CollectionType") == "Temporal"
    grids = coll.findall("Grid")
    assert len(grids) == 4
    for g in grids:
        assert g.find("Topology").get("TopologyType") == "Polyvertex"
        assert g.find("Geometry").get("GeometryType") == "XY"
        for item in g.iter("DataItem"):
            fname, path = item.text.strip().split(":")
            assert fname == os.path.basename(h5)
            dims = tuple(int(x) for x in item.get("Dimensions").split())
            assert f[path].shape == dims, (path, dims)
print("ok: HDF5 layout and XDMF sidecar of run", run_id)
