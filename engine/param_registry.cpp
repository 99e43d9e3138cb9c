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
  v.push_back(positive(t + ".young_modulus", "Pa", "Young's modulus E"));
  v.push_back(positive(t + ".bulk_modulus", "Pa", "true drained bulk modulus K"));
  v.push_back(positive(t + ".grain_bulk_modulus", "Pa", "grain bulk modulus Ks (a = 1 - K/Ks)"));
  v.push_back(positive(t + ".density", "kg/m^3", "bulk density of an element (mass = density x volume)"));
  v.push_back(positive(t + ".compressive_strength", "Pa", "uniaxial compressive strength sigma_c"));
  v.push_back(real(t + ".strength_ratio", "-", 1.0, inf, false, "lambda = sigma_c / sigma_t"));
  v.push_back(real(t + ".porosity", "-", 0.0, 1.0, true, "initial porosity phi0"));
  // above 1e-3 m^2 (far past any rock, and past Darcy flow) the implicit filtration solve cannot
  // meet its tolerance: at 1e20 m^2 it missed it in every step
  v.push_back(real(t + ".permeability", "m^2", 0.0, 1e-3, false,
                   "permeability k (0 = undrained; at most 1e-3)"));
  v.push_back(real(t + ".pore_pressure_factor", "-", 0.0, 1.0, false,
                   "b: weight of pore pressure in the yield and fracture criteria"));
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

  v.push_back(positive("sample.width", "m", "W, across the load"));
  v.push_back(positive("sample.height", "m", "H, along the load (default 2 W)"));
  v.push_back(positive("sample.element_size", "m", "d, centre distance of neighbours (default W/40)"));
  v.push_back(boolean("sample.periodic_x",
                      "periodic in x (uniaxial default false: free lateral faces; shear: always)"));

  add_material(v, "solid");

  v.push_back(positive("fluid.viscosity", "Pa s", "eta"));
  v.push_back(positive("fluid.bulk_modulus", "Pa", "K_fl"));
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
  v.push_back(text("fluid.skeleton", {"deformable", "rigid"},
                   "rigid: mechanics off, pore volumes fixed (pressure diffusion only)"));

  v.push_back(positive("loading.strain_rate", "1/s",
                       "epsilon_dot: uniaxial V/H; shear V_x/L (the surfaces' relative velocity)"));
  v.push_back(nonneg("loading.ramp_time", "s",
                     "smooth (sinusoidal) velocity ramp; default 5 transit times H/c_P"));

  v.push_back(real("numerics.dt_safety", "-", 0.0, 0.5, true, "dt = dt_safety * d / c_P"));
  v.push_back(nonneg("numerics.inertia_strain_rate", "1/s",
                     "mass scaling: the skeleton takes the inertia of a test at this strain rate "
                     "when the nominal rate is slower (density x (rate/strain_rate)^2; the fluid "
                     "keeps real time; 0: physical inertia)"));
  v.back().identity_neutral = "0.0";
  v.push_back(text("numerics.damping", {"pair_viscous", "local", "none"}, "damping law"));
  v.push_back(real("numerics.damping_ratio", "-", 0.0, 1.0, false,
                   "pair_viscous: fraction of critical; local: Cundall coefficient"));

  v.push_back(real("run.stop_drop_fraction", "-", 0.0, 1.0, true,
                   "stop when the stress falls below this fraction of its peak"));
  v.push_back(positive("run.max_strain", "-", "stop at this axial strain"));
  v.push_back(integer("run.max_steps", 1, 9.0e15, "stop after this many steps"));
  v.push_back(positive("run.max_time", "s", "stop at this simulated time"));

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
