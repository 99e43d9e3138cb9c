// HDF5 + XDMF writer of element snapshots.
#include "sweep/fields.hpp"

#include <fmt/format.h>
#include <hdf5.h>

#include <fstream>
#include <mutex>
#include <stdexcept>


namespace hca::sweep {

namespace {

std::mutex& hdf5_mutex() {  // the HDF5 library may be built without thread safety
  static std::mutex m;
  return m;
}

struct H5 {  // closes an HDF5 handle with its close function
  hid_t id;
  herr_t (*close)(hid_t);
  ~H5() {
    if (id >= 0) close(id);
  }
};

void check(hid_t id, const std::string& what) {
  if (id < 0) throw std::runtime_error("HDF5: cannot " + what);
}

void write_array(hid_t group, const std::string& name, const double* data, hsize_t rows, hsize_t cols) {
  const hsize_t dims[2] = {rows, cols};
  H5 space{H5Screate_simple(cols > 1 ? 2 : 1, dims, nullptr), H5Sclose};
  check(space.id, "create a dataspace");
  H5 ds{H5Dcreate2(group, name.c_str(), H5T_IEEE_F64LE, space.id, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose};
  check(ds.id, "create dataset " + name);
  if (rows * cols > 0 && H5Dwrite(ds.id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    throw std::runtime_error("HDF5: cannot write " + name);
}

void attr_double(hid_t obj, const std::string& name, double v) {
  H5 space{H5Screate(H5S_SCALAR), H5Sclose};
  H5 a{H5Acreate2(obj, name.c_str(), H5T_IEEE_F64LE, space.id, H5P_DEFAULT, H5P_DEFAULT), H5Aclose};
  check(a.id, "create attribute " + name);
  H5Awrite(a.id, H5T_NATIVE_DOUBLE, &v);
}

void attr_int(hid_t obj, const std::string& name, std::int64_t v) {
  H5 space{H5Screate(H5S_SCALAR), H5Sclose};
  H5 a{H5Acreate2(obj, name.c_str(), H5T_STD_I64LE, space.id, H5P_DEFAULT, H5P_DEFAULT), H5Aclose};
  check(a.id, "create attribute " + name);
  H5Awrite(a.id, H5T_NATIVE_INT64, &v);
}

void attr_string(hid_t obj, const std::string& name, const std::string& v) {
  H5 type{H5Tcopy(H5T_C_S1), H5Tclose};
  H5Tset_size(type.id, std::max<std::size_t>(1, v.size()));
  H5Tset_strpad(type.id, H5T_STR_NULLPAD);
  H5 space{H5Screate(H5S_SCALAR), H5Sclose};
  H5 a{H5Acreate2(obj, name.c_str(), type.id, space.id, H5P_DEFAULT, H5P_DEFAULT), H5Aclose};
  check(a.id, "create attribute " + name);
  H5Awrite(a.id, type.id, v.empty() ? " " : v.c_str());
}

}  // namespace

std::string xdmf_text(const std::string& h5_name, const std::vector<Snapshot>& snaps) {
  std::string x =
      "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf Version=\"3.0\">\n"
      "  <Domain>\n    <Grid Name=\"run\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (std::size_t k = 0; k < snaps.size(); ++k) {
    const auto& s = snaps[k];
    const std::string g = fmt::format("/snapshots/{:04d}", k);
    x += fmt::format("      <Grid Name=\"{}\" GridType=\"Uniform\">\n", s.label);
    x += fmt::format("        <Time Value=\"{:.17g}\"/>\n", s.time_s);
    x += fmt::format(
        "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{0}\" NodesPerElement=\"1\">\n"
        "          <DataItem Dimensions=\"{0}\" NumberType=\"Int\" Precision=\"8\" Format=\"HDF\">{1}:{2}/vertex</DataItem>\n"
        "        </Topology>\n",
        s.count, h5_name, g);
    x += fmt::format(
        "        <Geometry GeometryType=\"XY\">\n"
        "          <DataItem Dimensions=\"{} 2\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">{}:{}/xy</DataItem>\n"
        "        </Geometry>\n",
        s.count, h5_name, g);
    for (const auto& [name, v] : s.fields)
      x += fmt::format(
          "        <Attribute Name=\"{0}\" AttributeType=\"Scalar\" Center=\"Node\">\n"
          "          <DataItem Dimensions=\"{1}\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">{2}:{3}/{0}</DataItem>\n"
          "        </Attribute>\n",
          name, s.count, h5_name, g);
    x += "      </Grid>\n";
  }
  x += "    </Grid>\n  </Domain>\n</Xdmf>\n";
  return x;
}

void write_fields(const std::filesystem::path& h5, const std::vector<Snapshot>& snaps,
                  const nlohmann::json& attrs, const std::vector<ProbeProfile>& profiles) {
  std::filesystem::create_directories(h5.parent_path());
  const auto tmp = std::filesystem::path(h5.string() + ".tmp");
  {
    std::lock_guard<std::mutex> lock(hdf5_mutex());
    H5 file{H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose};
    check(file.id, "create " + tmp.string());
    attr_string(file.id, "format", "hca-fields-1");
    for (const auto& [k, v] : attrs.items()) {
      if (v.is_string()) attr_string(file.id, k, v.get<std::string>());
      else if (v.is_number_integer()) attr_int(file.id, k, v.get<std::int64_t>());
      else if (v.is_number()) attr_double(file.id, k, v.get<double>());
    }
    attr_int(file.id, "snapshot_count", std::int64_t(snaps.size()));
    H5 root{H5Gcreate2(file.id, "snapshots", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose};
    check(root.id, "create /snapshots");
    for (std::size_t k = 0; k < snaps.size(); ++k) {
      const auto& s = snaps[k];
      H5 g{H5Gcreate2(root.id, fmt::format("{:04d}", k).c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose};
      check(g.id, "create a snapshot group");
      attr_string(g.id, "label", s.label);
      attr_double(g.id, "time_s", s.time_s);
      attr_double(g.id, "axial_strain", s.strain);
      attr_int(g.id, "step", s.step);
      attr_int(g.id, "count", std::int64_t(s.count));
      write_array(g.id, "xy", s.xy.data(), s.count, 2);
      {
        std::vector<std::int64_t> vertex(s.count);
        for (std::size_t i = 0; i < s.count; ++i) vertex[i] = std::int64_t(i);
        const hsize_t dims[1] = {s.count};
        H5 space{H5Screate_simple(1, dims, nullptr), H5Sclose};
        H5 ds{H5Dcreate2(g.id, "vertex", H5T_STD_I64LE, space.id, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose};
        check(ds.id, "create dataset vertex");
        if (s.count) H5Dwrite(ds.id, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, vertex.data());
      }
      for (const auto& [name, v] : s.fields) write_array(g.id, name, v.data(), v.size(), 1);
    }
    // probe profiles: pore pressure and mean stress along the protocol's probe line
    H5 proot{H5Gcreate2(file.id, "profiles", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose};
    check(proot.id, "create /profiles");
    for (std::size_t k = 0; k < profiles.size(); ++k) {
      const auto& p = profiles[k];
      H5 g{H5Gcreate2(proot.id, fmt::format("{:04d}", k).c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose};
      check(g.id, "create a profile group");
      attr_string(g.id, "label", p.label);
      attr_double(g.id, p.strain_name.c_str(), p.strain);  // the protocol's reading names
      attr_double(g.id, p.stress_name.c_str(), p.stress);
      write_array(g.id, "x", p.x.data(), p.x.size(), 1);
      write_array(g.id, "pore_pressure", p.pressure.data(), p.pressure.size(), 1);
      write_array(g.id, "sigma_mean", p.mean.data(), p.mean.size(), 1);
    }
  }
  std::filesystem::rename(tmp, h5);
  auto xmf = h5;
  xmf.replace_extension(".xmf");
  const auto xtmp = std::filesystem::path(xmf.string() + ".tmp");
  {
    std::ofstream f(xtmp);
    f << xdmf_text(h5.filename().string(), snaps);
    if (!f) throw std::runtime_error("cannot write " + xtmp.string());
  }
  std::filesystem::rename(xtmp, xmf);
}

}  // namespace hca::sweep
