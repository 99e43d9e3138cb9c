// Resolving a scene: defaults, derived constants, consistency checks, canonical record, run id.
#include "engine/scene.hpp"

#include "engine/protocol.hpp"
#include "engine/scene_reader.hpp"
#include "engine/validity.hpp"

#include <fmt/format.h>
#include <openssl/evp.h>

#include <algorithm>
#include <cassert>
#include <cmath>

namespace hca {
namespace {

Material read_material(SceneReader& g, const std::string& t, const Material& d) {
  Material m = d;
  m.young_modulus_Pa = g.real(t + ".young_modulus", d.young_modulus_Pa);
  m.bulk_modulus_Pa = g.real(t + ".bulk_modulus", d.bulk_modulus_Pa);
  m.grain_bulk_modulus_Pa = g.real(t + ".grain_bulk_modulus", d.grain_bulk_modulus_Pa);
  m.density_kg_m3 = g.real(t + ".density", d.density_kg_m3);
  m.compressive_strength_Pa = g.real(t + ".compressive_strength", d.compressive_strength_Pa);
  m.strength_ratio = g.real(t + ".strength_ratio", d.strength_ratio);
  m.porosity = g.real(t + ".porosity", d.porosity);
  if (!(m.porosity < 1))
    throw InputError(g.where(t + ".porosity"), t + ".porosity", fmt::format("{}", m.porosity),
                     "porosity 1 leaves no solid skeleton (an element of pore alone)", "a porosity below 1");
  m.permeability_m2 = g.real(t + ".permeability", d.permeability_m2);
  m.pore_pressure_factor = g.real(t + ".pore_pressure_factor", d.pore_pressure_factor);
  m.internal_friction = g.real(t + ".internal_friction", d.internal_friction);
  m.dilatancy = g.real(t + ".dilatancy", d.dilatancy);
  m.yield_stress_Pa = g.real(t + ".yield_stress", d.yield_stress_Pa);
  m.hardening_modulus_Pa = g.real(t + ".hardening_modulus", d.hardening_modulus_Pa);
  m.contact_friction = g.real(t + ".contact_friction", d.contact_friction);
  static const char* kRules[] = {"effective", "total", "none"};
  const std::string pf = g.text(t + ".post_failure", kRules[d.post_failure]);
  m.post_failure = pf == "total" ? 1 : pf == "none" ? 2 : 0;  // law::PostFailure
  m.plasticity = g.boolean(t + ".plasticity", d.plasticity);
  m.fracture = g.boolean(t + ".fracture", d.fracture);
  m.strength_scatter = g.real(t + ".strength_scatter", d.strength_scatter);
  m.derive();
  const double nu = m.poisson_ratio;
  if (!(nu > -1 && nu < 0.5) || !(9 * m.bulk_modulus_Pa > m.young_modulus_Pa)) {
    throw InputError(g.where(t + ".bulk_modulus"), t + ".young_modulus, " + t + ".bulk_modulus",
                     fmt::format("{}, {}", m.young_modulus_Pa, m.bulk_modulus_Pa),
                     fmt::format("give Poisson's ratio nu = (3K - E)/(6K) = {:.4g}", nu),
                     "E and K with nu in (-1, 0.5), i.e. E < 9K");
  }
  // a = 1 - K/Ks acts only through the pore fluid (pair_biot_pressure is 0 when dry): a dry scene
  // is not refused for a Ks it never uses
  if (g.set.has_table("fluid") && !(m.grain_bulk_modulus_Pa >= m.bulk_modulus_Pa)) {
    throw InputError(g.where(t + ".grain_bulk_modulus"), t + ".grain_bulk_modulus",
                     fmt::format("{}", m.grain_bulk_modulus_Pa),
                     "gives a Biot coefficient a = 1 - K/Ks below 0",
                     fmt::format("Ks >= K = {} (Ks = K: a = 0, no coupling)", m.bulk_modulus_Pa));
  }
  return m;
}

}  // namespace

Material read_material_table(SceneReader& g, const std::string& table, const Material& defaults) {
  return read_material(g, table, defaults);
}

double mass_scale(double inertia_strain_rate_1_s, double strain_rate_1_s) {
  if (!(inertia_strain_rate_1_s > strain_rate_1_s)) return 1.0;
  const double r = inertia_strain_rate_1_s / strain_rate_1_s;
  return r * r;
}

double stable_dt_safety(double zeta) {
  return 0.4 * (std::sqrt(1 + 9 * zeta * zeta) - 3 * zeta);
}

double p_wave_speed(const Material& m, Plane plane) {
  const double G = m.shear_modulus_Pa, K = m.bulk_modulus_Pa, rho = m.density_kg_m3;
  if (plane == Plane::strain) return std::sqrt((K + 4 * G / 3) / rho);
  const double nu = m.poisson_ratio;
  return std::sqrt(m.young_modulus_Pa / (rho * (1 - nu * nu)));
}

double stress_rule_feedback_gain(const Material& m, Plane plane, double fluid_bulk_modulus_Pa) {
  const double beta_eff = plane == Plane::strain ? 1.0 : m.beta_plane_stress;
  return fluid_bulk_modulus_Pa * m.biot_a * m.biot_a * beta_eff / (m.porosity * m.bulk_modulus_Pa);
}

namespace {

const char* face_name(FluidFace f) {
  switch (f) {
    case FluidFace::drained: return "drained";
    case FluidFace::impermeable: return "impermeable";
    case FluidFace::periodic: return "periodic";
    case FluidFace::held: return "held";
  }
  return "?";
}

// scene.kind (default: the table's first row), scene.plane (the kind's default), scene.seed; a key
// that another kind owns is refused here, naming its kind.
const ProtocolSpec& resolve_kind(SceneReader& g, Scene& s) {
  s.kind = g.text("scene.kind", protocol_table().front().kind);
  const ProtocolSpec& spec = protocol_spec(s.kind);
  s.plane = g.text("scene.plane", spec.default_plane == Plane::stress ? "stress" : "strain") == "stress"
                ? Plane::stress
                : Plane::strain;
  s.seed = std::uint64_t(g.integer("scene.seed", 1));
  for (const auto& [key, p] : g.set.values()) {
    const ParamSpec* ks = find_param_spec(key);
    if (ks && !ks->kind.empty() && ks->kind != s.kind)
      throw InputError(p.where, key, to_string(p.value), fmt::format("belongs to the {} scene", ks->kind),
                       fmt::format("scene.kind = \"{}\", or remove the key", ks->kind));
  }
  return spec;
}

void check_sample(SceneReader& g, const Scene& s) {
  const double w_over_d = s.width_m / s.element_size_m;
  if (w_over_d < 4 - 1e-9) {
    throw InputError(g.where("sample.element_size"), "sample.element_size",
                     fmt::format("{}", s.element_size_m),
                     fmt::format("gives W/d = {:.3g}, too coarse", w_over_d),
                     fmt::format("d <= W/4 = {} m", s.width_m / 4));
  }
  const double rows = s.height_m / (s.element_size_m * std::sqrt(3.0) / 2);
  if (rows < 3) {
    throw InputError(g.where("sample.height"), "sample.height", fmt::format("{}", s.height_m),
                     "fewer than 3 element rows fit", "H >= 3 (sqrt(3)/2) d = 2.598 d");
  }
  if (w_over_d * rows > 5e7) {
    throw InputError(g.where("sample.element_size"), "sample.element_size",
                     fmt::format("{}", s.element_size_m),
                     fmt::format("gives about {:.3g} elements", w_over_d * rows),
                     "at most 5e7 elements");
  }
}

FluidFace read_face(SceneReader& g, const ProtocolSpec& spec, const std::string& key,
                    const std::string& fallback, bool surface) {
  const std::string v = g.text(key, fallback);
  const FluidFace f = v == "drained" ? FluidFace::drained
                      : v == "held"  ? FluidFace::held
                                     : FluidFace::impermeable;
  const auto& allowed = spec.surface_faces;
  if (surface && std::find(allowed.begin(), allowed.end(), f) == allowed.end()) {
    std::string list;
    for (const FluidFace a : allowed) list += fmt::format("{}\"{}\"", list.empty() ? "" : " or ", face_name(a));
    throw InputError(g.where(key), key, fmt::format("\"{}\"", v),
                     fmt::format("is not a surface condition of the {} scene", spec.kind), list);
  }
  return f;
}

FluidParams resolve_fluid(SceneReader& g, Scene& s, const ProtocolSpec& spec) {
  FluidParams f;
  f.viscosity_Pa_s = g.real("fluid.viscosity", 1e-3);
  f.bulk_modulus_Pa = g.real("fluid.bulk_modulus", 2.2e9);
  f.density_kg_m3 = g.real("fluid.density", 1000);
  f.initial_pressure_Pa = g.real("fluid.initial_pressure", 0.1e6);
  f.boundary_pressure_Pa = g.real("fluid.boundary_pressure", f.initial_pressure_Pa);
  f.biot_rule = g.text("fluid.pore_volume_rule", spec.default_pore_volume_rule) == "biot";
  f.rigid_skeleton = g.text("fluid.skeleton", "deformable") == "rigid";
  if (s.periodic_x) {
    for (const char* k : {"fluid.boundary_left", "fluid.boundary_right"})
      if (const Param* p = g.set.find(k))
        throw InputError(p->where, k, to_string(p->value),
                         "the sample is periodic in x: its lateral faces are periodic for the fluid",
                         "remove the key, or sample.periodic_x = false");
    f.left = f.right = FluidFace::periodic;
    s.resolved["fluid.boundary_left"] = s.resolved["fluid.boundary_right"] = "periodic";
  } else {
    f.left = read_face(g, spec, "fluid.boundary_left", "drained", false);
    f.right = read_face(g, spec, "fluid.boundary_right", "drained", false);
  }
  f.bottom = read_face(g, spec, "fluid.boundary_bottom", "impermeable", true);
  f.top = read_face(g, spec, "fluid.boundary_top", "impermeable", true);
  f.filtration = g.text("fluid.filtration", "auto");
  f.substep_safety = g.real("fluid.substep_safety", 0.5);
  f.drained_limit_ratio = g.real("fluid.drained_limit_ratio", 0.0);
  const Material& m = s.solid;
  f.feedback_gain = stress_rule_feedback_gain(m, s.plane, f.bulk_modulus_Pa);
  if (!f.biot_rule && !f.rigid_skeleton && f.feedback_gain >= 0.9) {
    // model.md 6.1, 11.13: the stress rule's feedback amplifies flow-induced pressure by 1/(1 - g)
    // with the gain of the scene's own closure; refuse set-ups near instability.
    const double beta_eff = s.plane == Plane::strain ? 1.0 : m.beta_plane_stress;
    throw InputError(g.where("solid.porosity"), "solid.porosity, fluid.bulk_modulus",
                     fmt::format("{}, {}", m.porosity, f.bulk_modulus_Pa),
                     fmt::format("the \"stress\" pore-volume rule's feedback gain K_fl a^2 beta/(phi0 K) "
                                 "= {:.3g} (plane {}, beta = {:.3g}) >= 0.9 makes the pore pressure unstable",
                                 f.feedback_gain, s.plane == Plane::strain ? "strain" : "stress", beta_eff),
                     "a gain below 0.9 (larger phi0 or K, smaller K_fl or a), or "
                     "fluid.pore_volume_rule = \"biot\" (constant Biot modulus, always stable)");
  }
  return f;
}

// Mass scaling (numerics.inertia_strain_rate) applies to a rate-driven test within the measured
// quasi-static inertia number.
void check_mass_scaling(SceneReader& g, const Scene& s) {
  if (!(s.numerics.inertia_strain_rate_1_s > 0)) return;
  const auto where = g.where("numerics.inertia_strain_rate");
  const std::string value = fmt::format("{}", s.numerics.inertia_strain_rate_1_s);
  if (!s.loading.rate_driven)
    throw InputError(where, "numerics.inertia_strain_rate", value,
                     "scales the inertia to a strain rate, and this test is not driven at a strain rate",
                     "a strain-rate-driven loading, or remove the key");
  // the inertia number of the scaled run: its wave transit over its loading time
  const double rate = std::max(s.loading.strain_rate_1_s, s.numerics.inertia_strain_rate_1_s);
  const double inertia_number = hca::inertia_number(s.solid, s.plane, rate, s.height_m);
  const double guard = protocol_spec(s.kind).quasi_static_inertia_number;
  if (s.numerics.mass_scale > 1 && inertia_number > guard)
    throw InputError(where, "numerics.inertia_strain_rate", value,
                     fmt::format("gives the skeleton the inertia of a test at {} 1/s: inertia "
                                 "number eps_dot H E / (c_P sigma_c) = {:.3g}, beyond the {} "
                                 "measured quasi-static in a {} scene",
                                 rate, inertia_number, guard, s.kind),
                     fmt::format("an inertia rate up to {:.4g} 1/s for this sample",
                                 s.numerics.inertia_strain_rate_1_s * guard / inertia_number));
}

// The drained-limit shortcut compares filtration with the loading time of a rate-driven test.
void check_drained_limit(SceneReader& g, const Scene& s) {
  if (!s.fluid || !(s.fluid->drained_limit_ratio > 0) || s.loading.rate_driven) return;
  throw InputError(g.where("fluid.drained_limit_ratio"), "fluid.drained_limit_ratio",
                   fmt::format("{}", s.fluid->drained_limit_ratio),
                   "compares filtration with the loading time of a strain-rate-driven test",
                   "a strain-rate-driven loading, or fluid.drained_limit_ratio = 0");
}

void resolve_numerics(SceneReader& g, Scene& s) {
  s.numerics.dt_safety = g.real("numerics.dt_safety", 0.15);
  const std::string damping = g.text("numerics.damping", "pair_viscous");
  s.numerics.damping = damping == "pair_viscous" ? Damping::pair_viscous
                       : damping == "local"      ? Damping::local
                                                 : Damping::none;
  s.numerics.damping_ratio = g.real("numerics.damping_ratio", 0.1);
  // the explicit step's stable bound with the pair dashpots (docs/model.md "Time step"): measured
  // limits 0.45+ (zeta = 0.1), 0.25-0.3 (0.3), 0.15-0.2 (0.5), 0.08-0.1 (1.0), about 0.5 undamped;
  // beyond them a run can shatter at a tiny stress and still end "ok". The bound is the form of
  // a damped oscillator's limit, sqrt(1 + x^2) - x, fitted below every measured limit.
  const double zeta = s.numerics.damping == Damping::pair_viscous ? s.numerics.damping_ratio : 0.0;
  const double bound = stable_dt_safety(zeta);
  if (s.numerics.dt_safety > bound)
    throw InputError(g.where(g.given("numerics.dt_safety") ? "numerics.dt_safety" : "numerics.damping_ratio"),
                     "numerics.dt_safety", fmt::format("{}", s.numerics.dt_safety),
                     fmt::format("is above the stable bound {:.3g} for pair damping ratio {}", bound, zeta),
                     "numerics.dt_safety <= 0.4 (sqrt(1 + (3 zeta)^2) - 3 zeta), zeta = "
                     "numerics.damping_ratio with pair_viscous damping (0 otherwise)");
}

void resolve_limits(SceneReader& g, Scene& s) {
  s.limits.stop_drop_fraction = g.real("run.stop_drop_fraction", 0.7);
  s.limits.max_strain = g.real("run.max_strain", 0.02);
  s.limits.max_steps = g.integer("run.max_steps", 50'000'000);
  s.limits.max_time_s = g.real("run.max_time", 0);
  s.limits.profile_every_strain = g.real("output.profile_every_strain", 0);
  s.limits.profile_every_time = g.real("output.profile_every_time", 0);
  s.limits.profile_strains = g.real_list("output.profile_strains");
  s.limits.series_every = g.integer("output.series_every", 0);
  s.limits.max_wall_s = g.real("output.max_wall_s", 0);
  if (!g.given("output.max_wall_s")) s.resolved.erase("output.max_wall_s");
}

}  // namespace

Scene resolve_scene(const ParamSet& given) {
  Scene s;
  s.file = given.file;
  SceneReader g{given, s.resolved};
  const ProtocolSpec& spec = resolve_kind(g, s);
  spec.resolve_sample(g, s);  // W, H, d, periodic with the kind's defaults
  check_sample(g, s);
  s.solid = read_material(g, "solid", spec.solid_defaults());
  if (given.has_table("fluid")) s.fluid = resolve_fluid(g, s, spec);
  // read before the protocol's keys: its default ramp follows the scaled wave speed
  s.numerics.inertia_strain_rate_1_s = g.real("numerics.inertia_strain_rate", 0.0);
  spec.resolve(g, s);  // the protocol's own keys (its loading, its materials, ...)
  assert(s.protocol_params);
  s.numerics.mass_scale = mass_scale(s.numerics.inertia_strain_rate_1_s, s.loading.strain_rate_1_s);
  s.loading.loading_time_s =
      s.solid.compressive_strength_Pa / s.solid.young_modulus_Pa / s.loading.strain_rate_1_s;
  check_mass_scaling(g, s);
  check_drained_limit(g, s);
  resolve_numerics(g, s);
  resolve_limits(g, s);
  return s;
}

void refuse_fluid_keys_on_dry_scene(const ParamSet& given) {
  if (given.has_table("fluid")) return;
  // keys that act only through the pore fluid have no effect in a dry scene: say so
  for (const char* key : {"solid.permeability", "solid.porosity", "solid.pore_pressure_factor",
                          "solid.grain_bulk_modulus"})
    if (const Param* p = given.find(key))
      throw InputError(p->where, key, to_string(p->value),
                       "acts only through the pore fluid, and this scene is dry (no [fluid] table)",
                       "a [fluid] table (e.g. fluid.viscosity = 1e-3) to saturate the sample, "
                       "or remove the key");
}

nlohmann::json identity_json(const Scene& scene) {
  nlohmann::json id = nlohmann::json::object();
  for (const auto& [k, v] : scene.resolved.items()) {
    const ParamSpec* spec = find_param_spec(k);
    if (!spec || !spec->identity) continue;
    if (!spec->identity_neutral.empty() && v.dump() == spec->identity_neutral) continue;
    id[k] = v;
  }
  return id;
}

std::string sha256_hex(const std::string& text) {
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  EVP_Digest(text.data(), text.size(), md, &len, EVP_sha256(), nullptr);
  std::string hex;
  for (unsigned int i = 0; i < len; ++i) hex += fmt::format("{:02x}", md[i]);
  return hex;
}

std::string run_id(const Scene& scene) {
  return sha256_hex(identity_json(scene).dump() + "\n" + kModelVersion).substr(0, 16);
}

}  // namespace hca
