// The registry of scene keys: every key the engine accepts, once, with unit, range and meaning.
// Names of physical parameters are the contract of ../shared/spec/parameters.md.
#include <fmt/format.h>

#include <limits>

#include "engine/params.hpp"
#include "engine/protocol.hpp"

namespace hca {
namespace {
constexpr double inf = std::numeric_limits<double>::infinity();

ParamSpec spec(std::string key, ParamType type, std::string unit, std::string doc) {
  ParamSpec s;
  s.key = std::move(key);
  s.type = type;
  s.unit = std::move(unit);
  s.doc = std::move(doc);
  return s;
}

}  // namespace

namespace keys {
void narrow(std::vector<ParamSpec>& v, std::string rule, std::vector<RangeCase> cases) {
  v.back().range_rule = std::move(rule);
  v.back().range_cases = std::move(cases);
}
RangeCase at(std::string when, std::vector<std::string> sets, double lo, double hi, bool lo_open,
             bool hi_open, bool dry) {
  return RangeCase{std::move(when), std::move(sets), dry, lo, hi, lo_open, hi_open};
}

ParamSpec real(std::string key, std::string unit, double lo, double hi, bool lo_open,
               std::string doc) {
  ParamSpec s = spec(std::move(key), ParamType::real, std::move(unit), std::move(doc));
  s.lo = lo;
  s.hi = hi;
  s.has_range = true;
  s.lo_open = lo_open;
  return s;
}
ParamSpec positive(std::string key, std::string unit, std::string doc) {
  return real(std::move(key), std::move(unit), 0.0, inf, true, std::move(doc));
}
ParamSpec nonneg(std::string key, std::string unit, std::string doc) {
  return real(std::move(key), std::move(unit), 0.0, inf, false, std::move(doc));
}
ParamSpec integer(std::string key, double lo, double hi, std::string doc, bool identity) {
  ParamSpec s = spec(std::move(key), ParamType::integer, "-", std::move(doc));
  s.lo = lo;
  s.hi = hi;
  s.has_range = true;
  s.identity = identity;
  return s;
}
ParamSpec text(std::string key, std::vector<std::string> choices, std::string doc,
               bool identity) {
  ParamSpec s = spec(std::move(key), ParamType::text, "", std::move(doc));
  s.choices = std::move(choices);
  s.identity = identity;
  return s;
}
ParamSpec boolean(std::string key, std::string doc, bool identity) {
  ParamSpec s = spec(std::move(key), ParamType::boolean, "", std::move(doc));
  s.identity = identity;
  return s;
}

void add_material(std::vector<ParamSpec>& v, const std::string& t) {
  // the ranges other keys give (read_material, resolve_fluid in engine/scene.cpp), at the defaults
  // of the solid (a uniaxial scene: plane stress, the "stress" pore-volume rule) or of the layer
  // (a shear scene: plane strain, the "biot" rule; every interface.* key defaults to the solid's)
  const bool solid = t == "solid";
  const std::string dry = "without a [fluid] table";
  const std::string wet_only = solid ? "; `hca run` refuses it in a dry scene (no [fluid] table)" : "";
  const std::string gain =
      "with a [fluid] table and the \"stress\" pore-volume rule (the uniaxial default), the "
      "feedback gain K_fl a^2 beta/(phi0 K) below 0.9";
  v.push_back(positive(t + ".young_modulus", "Pa", "Young's modulus E"));
  narrow(v, fmt::format("below 9 K ({}.bulk_modulus: Poisson's ratio nu = (3K - E)/(6K) > -1)", t),
         {at("", {}, 0, 1.125e11, true, true)});
  v.push_back(positive(t + ".bulk_modulus", "Pa", "true drained bulk modulus K"));
  if (solid)
    narrow(v, "above E/9 (solid.young_modulus: nu > -1); with a [fluid] table at most "
              "solid.grain_bulk_modulus (a >= 0); " + gain,
           {at("", {}, 7.789e9, 3.57e10, true, false),
            at("in a shear scene", {"scene.kind=shear"}, 1.667e9, 3.57e10, true, false),
            at(dry, {}, 1.667e9, inf, true, false, true)});
  else
    narrow(v, fmt::format("above E/9 ({0}.young_modulus: nu > -1); with a [fluid] table at most "
                          "{0}.grain_bulk_modulus (a >= 0)", t),
           {at("", {}, 1.667e9, 3.57e10, true, false), at(dry, {}, 1.667e9, inf, true, false, true)});
  v.push_back(positive(t + ".grain_bulk_modulus", "Pa", "grain bulk modulus Ks (a = 1 - K/Ks)"));
  narrow(v, fmt::format("with a [fluid] table at least {}.bulk_modulus (a = 1 - K/Ks >= 0); a dry "
                        "scene does not check it{}", t, wet_only),
         {at("", {}, 1.25e10, inf, false, false), at(dry, {}, 0, inf, true, false, true)});
  v.push_back(positive(t + ".density", "kg/m^3", "bulk density of an element (mass = density x volume)"));
  v.push_back(positive(t + ".compressive_strength", "Pa", "uniaxial compressive strength sigma_c"));
  v.push_back(real(t + ".strength_ratio", "-", 1.0, inf, false, "lambda = sigma_c / sigma_t"));
  v.push_back(real(t + ".porosity", "-", 0.0, 1.0, true, "initial porosity phi0"));
  const std::string solid_left = "below 1 (porosity 1 leaves no solid skeleton)";
  if (solid)
    narrow(v, solid_left + "; " + gain + wet_only,
           {at("", {}, 0.03146, 1, true, true), at("in a shear scene", {"scene.kind=shear"}, 0, 1, true, true),
            at(dry, {}, 0, 1, true, true, true)});
  else
    narrow(v, solid_left, {at("", {}, 0, 1, true, true), at(dry, {}, 0, 1, true, true, true)});
  // above 1e-3 m^2 (far past any rock, and past Darcy flow) the implicit filtration solve cannot
  // meet its tolerance: at 1e20 m^2 it missed it in every step
  v.push_back(real(t + ".permeability", "m^2", 0.0, 1e-3, false,
                   "permeability k (0 = undrained; at most 1e-3)"));
  if (solid) narrow(v, wet_only.substr(2));
  v.push_back(real(t + ".pore_pressure_factor", "-", 0.0, 1.0, false,
                   "b: weight of pore pressure in the yield and fracture criteria"));
  if (solid) narrow(v, wet_only.substr(2));
  v.push_back(nonneg(t + ".internal_friction", "-", "beta of the Mises-Schleicher yield criterion"));
  v.push_back(nonneg(t + ".dilatancy", "-", "Lambda of the Nikolaevskiy flow rule"));
  v.push_back(positive(t + ".yield_stress", "Pa", "Y0, the initial yield stress of the yield criterion"));
  v.push_back(nonneg(t + ".hardening_modulus", "Pa",
                     "h: linear strain hardening of the yield stress, Y = Y0 + h gamma_p (0: ideal)"));
  v.back().identity_neutral = "0.0";
  v.push_back(nonneg(t + ".contact_friction", "-", "Coulomb friction mu of unlinked pairs"));
  v.push_back(text(t + ".post_failure", {"effective", "total", "none"},
                   "what a broken pair carries: compression and friction on the effective stress "
                   "(default), on the total stress, or nothing"));
  v.back().identity_neutral = "\"effective\"";
  v.push_back(boolean(t + ".plasticity", "Nikolaevskiy plasticity on (default false)"));
  v.push_back(boolean(t + ".fracture", "Drucker-Prager pair fracture on (default true)"));
  v.push_back(nonneg(t + ".strength_scatter", "-",
                     "relative std. dev. of sigma_c per linked pair (seeded, default 0)"));
}

}  // namespace keys

namespace {
using namespace keys;

std::vector<ParamSpec> build() {
  std::vector<ParamSpec> v;
  std::vector<std::string> kinds;
  std::string kinds_doc, planes_doc;
  for (const ProtocolSpec& p : protocol_table()) {
    kinds.push_back(p.kind);
    kinds_doc += fmt::format("{}{}: {}", kinds_doc.empty() ? "" : "; ", p.kind, p.doc);
    planes_doc += fmt::format("{}{} default: {}", planes_doc.empty() ? "" : "; ", p.kind,
                              p.default_plane == Plane::stress ? "stress" : "strain");
  }
  v.push_back(text("scene.kind", kinds, "benchmark problem (" + kinds_doc + ")"));
  v.push_back(text("scene.plane", {"stress", "strain"}, "2D closure (" + planes_doc + ")"));
  v.push_back(integer("scene.seed", 0, 9.0e15, "seed of every random choice in the scene"));

  // check_sample (engine/scene.cpp) and the shear kind's resolve_sample, resolve
  const std::string rows = "at most 5e7 elements, W H / ((sqrt(3)/2) d^2)";
  v.push_back(positive("sample.width", "m", "W, across the load"));
  narrow(v, "at least 4 d (sample.element_size), " + rows + "; shear: at least H/2",
         {at("in a shear scene", {"scene.kind=shear"}, 0.005, 62.65, false, false)});
  v.push_back(positive("sample.height", "m", "H, along the load (default 2 W)"));
  narrow(v, "at least 3 rows, H >= 3 (sqrt(3)/2) d (sample.element_size), " + rows +
                "; shear: at most 2 W",
         {at("", {}, 6.495e-4, 270.6, false, false)});
  v.push_back(positive("sample.element_size", "m", "d, centre distance of neighbours (default W/40)"));
  narrow(v, "at most W/4 and H / (3 sqrt(3)/2) (3 rows), " + rows +
                "; shear: the layer at least one row (sample.interface_width)",
         {at("", {}, 2.149e-6, 2.5e-3, false, false),
          at("in a shear scene", {"scene.kind=shear"}, 1.075e-6, 1.2e-3, false, false)});
  v.push_back(boolean("sample.periodic_x",
                      "periodic in x (uniaxial default false: free lateral faces; shear: always)"));
  narrow(v, "shear: true only");

  add_material(v, "solid");

  v.push_back(positive("fluid.viscosity", "Pa s", "eta"));
  v.push_back(positive("fluid.bulk_modulus", "Pa", "K_fl"));
  narrow(v, "with the \"stress\" pore-volume rule (the uniaxial default), the feedback gain "
            "K_fl a^2 beta/(phi0 K) below 0.9",
         {at("", {}, 0, 6.993e9, true, true), at("in a shear scene", {"scene.kind=shear"}, 0, inf, true, false)});
  v.push_back(positive("fluid.density", "kg/m^3", "rho_fl^0 at P0"));
  v.push_back(nonneg("fluid.initial_pressure", "Pa", "P0"));
  v.push_back(text("fluid.pore_volume_rule", {"stress", "biot"}, "pore-volume update rule"));
  v.push_back(nonneg("fluid.boundary_pressure", "Pa", "reservoir pressure of drained faces (default P0)"));
  for (const char* face : {"left", "right"})
    v.push_back(text(std::string("fluid.boundary_") + face, {"drained", "impermeable"},
                     "fluid boundary of the face (uniaxial: lateral drained, platens impermeable)"));
  for (const char* face : {"bottom", "top"})
    v.push_back(text(std::string("fluid.boundary_") + face, {"drained", "impermeable", "held"},
                     "fluid boundary of the face (uniaxial: platens impermeable; shear: "
                     "impermeable, or held at the pressure it has when shear starts)"));
  v.push_back(text("fluid.filtration", {"auto", "explicit", "implicit"},
                   "filtration time stepping: explicit sub-steps, backward Euler, or the cheaper"));
  v.push_back(real("fluid.substep_safety", "-", 0.0, 1.0, true,
                   "explicit filtration sub-step as a fraction of its stability bound"));
  v.push_back(real("fluid.drained_limit_ratio", "-", 0.0, 0.005, false,
                   "take the drained limit (every pore pressure held at the boundary pressure, "
                   "no filtration stage) when t_filtration / t_loading is below this "
                   "(0: never; docs/model.md \"Regime shortcut\")"));
  v.back().identity_neutral = "0.0";
  narrow(v, "above 0 only in a strain-rate-driven test (not uniaxial loading.mode = \"stress\" or \"force\")",
         {at("loading.mode = \"stress\"", {"loading.mode=stress", "loading.target_stress=1e6", "run.max_time=1"},
             0, 0, false, false)});
  v.push_back(text("fluid.skeleton", {"deformable", "rigid"},
                   "rigid: mechanics off, pore volumes fixed (pressure diffusion only)"));

  v.push_back(positive("loading.strain_rate", "1/s",
                       "epsilon_dot: uniaxial V/H; shear V_x/L (the surfaces' relative velocity)"));
  v.push_back(nonneg("loading.ramp_time", "s",
                     "smooth (sinusoidal) velocity ramp; default 5 transit times H/c_P"));

  // resolve_numerics (engine/scene.cpp): stable_dt_safety
  v.push_back(real("numerics.dt_safety", "-", 0.0, 0.4, true, "dt = dt_safety * d / c_P"));
  narrow(v, "at most 0.4 (sqrt(1 + (3 zeta)^2) - 3 zeta), zeta = numerics.damping_ratio with "
            "pair_viscous damping (0 otherwise)",
         {at("at the default numerics.damping_ratio = 0.1 with pair_viscous damping", {}, 0, 0.2976, true, false),
          at("numerics.damping = \"local\"", {"numerics.damping=local"}, 0, 0.4, true, false),
          at("numerics.damping = \"none\"", {"numerics.damping=none"}, 0, 0.4, true, false)});
  v.push_back(nonneg("numerics.inertia_strain_rate", "1/s",
                     "mass scaling: the skeleton takes the inertia of a test at this strain rate "
                     "when the nominal rate is slower (density x (rate/strain_rate)^2; the fluid "
                     "keeps real time; 0: physical inertia)"));
  v.back().identity_neutral = "0.0";
  narrow(v, "above 0 only in a strain-rate-driven test (not uniaxial loading.mode = \"stress\" or "
            "\"force\"); above loading.strain_rate, the scaled test's inertia number "
            "eps_dot H E / (c_P sigma_c) at most the kind's measured quasi-static one (uniaxial "
            "0.045, shear 0.037)",
         {at("", {}, 0, 27.52, false, false),
          at("in a shear scene", {"scene.kind=shear"}, 0, 50.08, false, false),
          at("loading.mode = \"stress\"", {"loading.mode=stress", "loading.target_stress=1e6", "run.max_time=1"},
             0, 0, false, false)});
  v.push_back(text("numerics.damping", {"pair_viscous", "local", "none"}, "damping law"));
  v.push_back(real("numerics.damping_ratio", "-", 0.0, 1.0, false,
                   "pair_viscous: fraction of critical; local: Cundall coefficient"));
  narrow(v, "with pair_viscous damping, numerics.dt_safety at most 0.4 (sqrt(1 + (3 zeta)^2) - 3 zeta) "
            "bounds it",
         {at("at the default numerics.dt_safety = 0.15", {}, 0, 0.3819, false, false),
          at("numerics.damping = \"none\"", {"numerics.damping=none"}, 0, 1, false, false)});

  v.push_back(real("run.stop_drop_fraction", "-", 0.0, 1.0, true,
                   "stop when the stress falls below this fraction of its peak"));
  v.push_back(positive("run.max_strain", "-", "stop at this axial strain"));
  v.push_back(integer("run.max_steps", 1, 9.0e15, "stop after this many steps"));
  v.push_back(nonneg("run.max_time", "s", "stop at this simulated time (0: no limit)"));
  narrow(v, "0 or unset: no limit; uniaxial loading.mode = \"stress\" or \"force\" needs it > 0",
         {at("loading.mode = \"stress\"", {"loading.mode=stress", "loading.target_stress=1e6"}, 0, inf, true, false)});

  v.push_back(integer("output.series_every", 0, 9.0e15,
                      "write a series row every N steps (0: about 2000 rows)", false));
  v.push_back(nonneg("output.profile_every_strain", "-",
                     "write probe profiles every this much axial strain (0: at the peak only)"));
  v.back().identity = false;
  {
    ParamSpec l = spec("output.profile_strains", ParamType::real_list, "-",
                       "write probe profiles at these strains (loading sense; the shear scene: shear "
                       "strain), besides the peak");
    l.identity = false;
    v.push_back(l);
  }
  v.push_back(nonneg("output.profile_every_time", "s",
                     "write probe profiles every this much simulated time (0: none)"));
  v.back().identity = false;
  v.push_back(positive("output.max_wall_s", "s", "give up after this wall time (status timeout)"));
  narrow(v, "unset: no limit");
  v.back().identity = false;

  // every kind's own keys, owned by it
  for (const ProtocolSpec& p : protocol_table()) {
    const std::size_t first = v.size();
    p.add_keys(v);
    for (std::size_t k = first; k < v.size(); ++k) v[k].kind = p.kind;
  }
  return v;
}

}  // namespace

const std::vector<ParamSpec>& param_specs() {
  static const std::vector<ParamSpec> specs = build();
  return specs;
}

const ParamSpec* find_param_spec(std::string_view key) {
  for (const auto& s : param_specs())
    if (s.key == key) return &s;
  return nullptr;
}

}  // namespace hca
