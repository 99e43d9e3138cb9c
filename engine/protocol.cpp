// The table of scene kinds and the series columns every protocol shares.
#include "engine/protocol.hpp"

#include <stdexcept>

#include "engine/protocols/shear.hpp"
#include "engine/protocols/uniaxial.hpp"
#include "engine/simulation.hpp"

namespace hca {

// One row per scene kind; the first is the default scene.kind.
const std::vector<ProtocolSpec>& protocol_table() {
  static const std::vector<ProtocolSpec> table = {
      UniaxialProtocol::spec(),
      ShearProtocol::spec(),
  };
  return table;
}

const ProtocolSpec& protocol_spec(const std::string& kind) {
  for (const auto& p : protocol_table())
    if (kind == p.kind) return p;
  throw std::logic_error("no protocol for scene.kind = " + kind);
}

const char* status_class_name(StatusClass c) {
  switch (c) {
    case StatusClass::finished: return "finished";
    case StatusClass::not_fitted: return "not_fitted";
    case StatusClass::failed: return "failed";
  }
  return "?";
}

const std::vector<StatusSpec>& run_statuses() {
  static const std::vector<StatusSpec> all = [] {
    std::vector<StatusSpec> v = {
        {"ok", StatusClass::finished, "the protocol's stop rule: a strength"},
        {"max_strain", StatusClass::not_fitted, "reached run.max_strain before the stop rule"},
        {"max_time", StatusClass::not_fitted, "reached run.max_time (a duration, not a strength)"},
        {"max_steps", StatusClass::not_fitted, "reached run.max_steps"},
        {"timeout", StatusClass::failed, "exceeded output.max_wall_s"},
        {"unstable", StatusClass::failed, "a non-finite state or runaway kinetic energy"},
        {"fluid_unconverged", StatusClass::failed,
         "filtration solves missed their tolerance or pressure updates had no root"},
        {"error", StatusClass::failed, "the run threw (hca sweep records the message)"},
    };
    for (const ProtocolSpec& p : protocol_table())
      for (const StatusSpec& st : p.statuses) v.push_back(st);
    return v;
  }();
  return all;
}

std::optional<StatusClass> status_class(std::string_view status) {
  for (const StatusSpec& s : run_statuses())
    if (status == s.name) return s.cls;
  return std::nullopt;
}

std::string status_meaning(std::string_view status) {
  for (const StatusSpec& s : run_statuses())
    if (status == s.name) return s.meaning;
  return "an unknown status";
}

std::vector<std::string> statuses_of(StatusClass c) {
  std::vector<std::string> v;
  for (const StatusSpec& s : run_statuses())
    if (s.cls == c) v.push_back(s.name);
  return v;
}

Lattice sample_lattice(const Scene& scene) {
  const ProtocolSpec& spec = protocol_spec(scene.kind);
  if (spec.lattice) return spec.lattice(scene);
  return make_hex_lattice(scene.width_m, scene.height_m, scene.element_size_m, scene.periodic_x);
}

Material solid_of(const nlohmann::json& r) {
  Material m;
  m.young_modulus_Pa = r.at("solid.young_modulus").get<double>();
  m.bulk_modulus_Pa = r.at("solid.bulk_modulus").get<double>();
  m.grain_bulk_modulus_Pa = r.at("solid.grain_bulk_modulus").get<double>();
  m.porosity = r.at("solid.porosity").get<double>();
  m.density_kg_m3 = r.at("solid.density").get<double>();
  m.compressive_strength_Pa = r.at("solid.compressive_strength").get<double>();
  m.derive();
  return m;
}

nlohmann::json derived_values(const nlohmann::json& r) {
  const ProtocolSpec& spec = protocol_spec(r.at("scene.kind").get<std::string>());
  nlohmann::json j = spec.derived_layout(r);
  if (r.contains("fluid.viscosity")) {  // a wet scene records every fluid.* key
    const Material m = solid_of(r);
    j["solid_poisson_ratio"] = m.poisson_ratio;
    j["solid_biot_a"] = m.biot_a;
    const Plane plane = r.at("scene.plane").get<std::string>() == "stress" ? Plane::stress : Plane::strain;
    j["fluid_feedback_gain"] = stress_rule_feedback_gain(m, plane, r.at("fluid.bulk_modulus").get<double>());
  }
  return j;
}

std::vector<SeriesColumn> common_series_columns() {
  return {
      {"broken_pairs", [](const Simulation& s) { return double(s.broken_pairs()); }},
      {"kinetic_energy_J", [](const Simulation& s) { return s.kinetic_energy(); }},
      {"internal_work_J", [](const Simulation& s) { return s.energy().internal_work; }},
      {"external_work_J", [](const Simulation& s) { return s.energy().external_work; }},
      {"damping_work_J", [](const Simulation& s) { return s.energy().damping_work; }},
  };
}

}  // namespace hca
