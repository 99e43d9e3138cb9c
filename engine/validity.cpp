#include "engine/validity.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "engine/protocol.hpp"
#include "engine/scene.hpp"

namespace hca {

double inertia_number(const Material& m, Plane plane, double rate_1_s, double height_m) {
  return rate_1_s * height_m / (p_wave_speed(m, plane) * (m.compressive_strength_Pa / m.young_modulus_Pa));
}

double inertia_number(const nlohmann::json& r) {
  const ProtocolSpec& spec = protocol_spec(r.at("scene.kind").get<std::string>());
  if (!spec.rate_driven(r)) return 0;
  const Plane plane = r.at("scene.plane").get<std::string>() == "stress" ? Plane::stress : Plane::strain;
  const double rate = std::max(r.at("loading.strain_rate").get<double>(), r.value("numerics.inertia_strain_rate", 0.0));
  return inertia_number(solid_of(r), plane, rate, r.at("sample.height").get<double>());
}

std::vector<ValidityFlag> validity_flags(const nlohmann::json& r) {
  const ProtocolSpec& spec = protocol_spec(r.at("scene.kind").get<std::string>());
  std::vector<ValidityFlag> flags;
  const double I = inertia_number(r);
  auto inertia = [&](const char* name, double limit, std::vector<std::string> outcomes) {
    if (!(I > limit)) return;
    flags.push_back({name, std::move(outcomes), I, limit, fmt::format("inertia number {:.3g} > {:g}", I, limit)});
  };
  inertia("inertia:peak", spec.quasi_static_inertia_number, {"strength_Pa", "strain_at_peak"});
  inertia("inertia:first_failure", spec.first_failure_inertia_number,
          {"first_failure_stress_Pa", "first_failure_strain"});
  return flags;
}

nlohmann::json to_json(const std::vector<ValidityFlag>& flags) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& f : flags)
    a.push_back({{"name", f.name}, {"outcomes", f.outcomes}, {"value", f.value}, {"limit", f.limit}, {"text", f.text}});
  return a;
}

}  // namespace hca
