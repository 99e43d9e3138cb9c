// The table of scene kinds and the series columns every protocol shares.
#include "engine/protocol.hpp"

#include <stdexcept>

#include "engine/protocols/shear.hpp"
#include "engine/protocols/uniaxial.hpp"
#include "engine/simulation.hpp"

namespace hca {

const std::vector<ProtocolSpec>& protocol_table() {
  static const std::vector<ProtocolSpec> table = {
      {"uniaxial", &UniaxialProtocol::resolve_sample, &UniaxialProtocol::solid_defaults, "stress",
       &UniaxialProtocol::resolve, &UniaxialProtocol::make},
      {"shear", &ShearProtocol::resolve_sample, &ShearProtocol::solid_defaults, "biot",
       &ShearProtocol::resolve, &ShearProtocol::make},
  };
  return table;
}

const ProtocolSpec& protocol_spec(const std::string& kind) {
  for (const auto& p : protocol_table())
    if (kind == p.kind) return p;
  throw std::logic_error("no protocol for scene.kind = " + kind);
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
