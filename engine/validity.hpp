#pragma once
// The validity envelope (docs/model.md "The validity envelope"): the measured limits of the model
// that a resolved scene is beyond, each naming the outcomes it guards. Computed from the resolved
// scene record alone (Scene::resolved, or a stored run's scene), so that a run and every reader of
// a stored run agree on it.
//
// Limits so far (each kind's numbers in its ProtocolSpec):
//   inertia:peak           I = eps_dot_eff H E / (c_P sigma_c) > quasi_static_inertia_number
//                          guards the strength (the peak) and its strain
//   inertia:first_failure  I > first_failure_inertia_number: guards the first failure and its strain
// eps_dot_eff = max(loading.strain_rate, numerics.inertia_strain_rate) in a strain-rate-driven
// test; a stress- or force-driven one has no rate limit.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/scene.hpp"

namespace hca {

struct ValidityFlag {
  std::string name;                   // "inertia:peak"
  std::vector<std::string> outcomes;  // the outcomes it guards
  double value = 0, limit = 0;        // the scene's number and the measured limit
  std::string text;                   // "inertia number 0.29 > 0.045"
};

// The inertia number eps_dot H E / (c_P sigma_c) of a test at rate eps_dot on a sample of height
// H of this solid: its wave transit over its loading time to sigma_c / E.
double inertia_number(const Material& solid, Plane plane, double rate_1_s, double height_m);
// The same of a resolved scene record at eps_dot_eff (0 when not rate-driven).
double inertia_number(const nlohmann::json& resolved);
// Every limit the scene is beyond (empty inside the envelope).
std::vector<ValidityFlag> validity_flags(const nlohmann::json& resolved);
// The flags as summary.json records them.
nlohmann::json to_json(const std::vector<ValidityFlag>& flags);

}  // namespace hca
