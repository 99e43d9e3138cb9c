#pragma once
// The fully resolved scene: every parameter with its default filled in, derived material
// constants, and the canonical record that a run stores and hashes for its run id.
//
// Contract: resolve_scene() either returns a Scene that the engine can run as is, or throws
// InputError naming the key, its value and what is allowed. Physical consistency (E and K giving
// nu in (-1, 0.5), W/d >= 4, ...) is checked here, at the edge; kernels only assert.
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "engine/material.hpp"
#include "engine/params.hpp"

namespace hca {

// Bumped whenever a change of the engine changes the numbers a scene produces.
// hca-model-2: the pore-volume rule sees the plastic return (wet plastic runs moved; uniaxial
// elastic-brittle results are bit for bit those of hca-model-1, tests/study/test_golden_uniaxial.py)
// hca-model-3: a shear run that stops on a stress drop without band fracture ends
// drop_without_band (not fitted), no longer ok; shear runs record the layer's rows and the blocks
// at the start of stage 2, at the peak and at 0.96 of the peak strain (the numbers of every run
// are bit for bit those of hca-model-2)
// hca-model-4: the shear layer's default hardening h is 0.3 GPa (2 GPa before) and its yield
// stress Y0 13.56 MPa (the solid's 21.7 MPa before), chosen from the paper's pressure facts
// (docs/results.md); a run that sets both interface keys is bit for bit that of hca-model-3, but a wet run that ended at a limit or without band fracture with
// unsolved pore pressures now ends fluid_unconverged (as an ok run did)
inline constexpr const char* kModelVersion = "hca-model-4";

enum class Plane { stress, strain };
enum class Damping { pair_viscous, local, none };

// held: impermeable until the protocol holds the face's pore pressure (the shear scene's permeable
// variant: at the value it has when shear starts)
enum class FluidFace { drained, impermeable, periodic, held };
enum class Filtration { explicit_substeps, implicit };

struct FluidParams {
  double viscosity_Pa_s = 1e-3;
  double bulk_modulus_Pa = 2.2e9;
  double density_kg_m3 = 1000;
  double initial_pressure_Pa = 0.1e6;   // P0 in the sample at t = 0
  double boundary_pressure_Pa = 0.1e6;  // reservoir pressure of drained faces
  bool biot_rule = false;               // fluid.pore_volume_rule = "biot" (default "stress")
  bool rigid_skeleton = false;          // mechanics off, pore volumes fixed
  FluidFace left = FluidFace::drained, right = FluidFace::drained;
  FluidFace bottom = FluidFace::impermeable, top = FluidFace::impermeable;
  std::string filtration = "auto";      // auto | explicit | implicit (resolved at set-up)
  double substep_safety = 0.5;          // explicit sub-step = safety x stability bound
  double drained_limit_ratio = 0;       // drained limit below this t_filtr / t_load (0: never)
  double feedback_gain = 0;             // g = K_fl a^2 beta_eff/(phi K) (rule "stress")
};

// The loading every kind has: the nominal strain rate and the ramp to it. A kind's own loading
// keys (the uniaxial mode and direction, the shear normal stress) are in its ProtocolParams.
struct Loading {
  double strain_rate_1_s = 1.0;
  double ramp_time_s = 0;     // resolved (default 5 H / c_P)
  // the kind says (ProtocolSpec::resolve): the test is driven at strain_rate_1_s, so mass scaling
  // and the drained-limit shortcut, which compare with the loading time, apply
  bool rate_driven = true;
  double loading_time_s = 0;  // resolved: sigma_c / (E strain_rate) of the solid, the time to failure
};

// The parameters a kind owns (engine/protocols/<kind>.hpp derives its struct from this). Its
// resolver fills them; only its protocol reads them.
struct ProtocolParams {
  virtual ~ProtocolParams() = default;
};

struct Numerics {
  double dt_safety = 0.15;
  Damping damping = Damping::pair_viscous;
  double damping_ratio = 0.1;
  double inertia_strain_rate_1_s = 0;  // 0: physical inertia
  double mass_scale = 1;               // resolved: (inertia rate / strain rate)^2, at least 1
};

struct RunLimits {
  double stop_drop_fraction = 0.7;
  double max_strain = 0.02;
  std::int64_t max_steps = 50'000'000;
  double max_time_s = 0;          // 0: none
  double profile_every_strain = 0;  // probe profiles every this much strain (0: at the peak only)
  double profile_every_time = 0;    // and every this much simulated time (0: none)
  std::vector<double> profile_strains;  // and at these strains (ascending)
  double max_wall_s = 0;        // 0: none
  std::int64_t series_every = 0;  // 0: about 2000 rows
};

struct Scene {
  std::string kind;  // scene.kind (default: the first row of protocol_table())
  Plane plane = Plane::stress;
  std::uint64_t seed = 1;
  double width_m = 0.01, height_m = 0.02, element_size_m = 0.01 / 40;
  bool periodic_x = false;
  Material solid;
  std::optional<FluidParams> fluid;  // absent: a dry scene, no fluid state exists
  Loading loading;
  std::shared_ptr<const ProtocolParams> protocol_params;  // the kind's own (never null after resolve)
  Numerics numerics;
  RunLimits limits;
  nlohmann::json resolved;  // every key → resolved value, sorted; what the run records
  std::string file;         // where it came from (not part of the identity)
};

Scene resolve_scene(const ParamSet& given);
// `hca run`: refuses the solid keys that act only through the pore fluid (permeability, porosity,
// b, Ks) when the scene is dry (they would have no effect). Studies do not call it yet.
void refuse_fluid_keys_on_dry_scene(const ParamSet& given);
// Keys that enter the run id (physics and numerics; output keys excluded), canonical order.
nlohmann::json identity_json(const Scene& scene);
// Hex digest of the canonical identity JSON and kModelVersion.
std::string run_id(const Scene& scene);
std::string sha256_hex(const std::string& text);

// The "stress" pore-volume rule's feedback gain g = K_fl a^2 beta_eff/(phi0 K) (model.md 6.1,
// 11.13; beta_eff = 1 in plane strain, 1 - K/(lambda_L + 2G) in plane stress).
double stress_rule_feedback_gain(const Material& m, Plane plane, double fluid_bulk_modulus_Pa);

// P-wave speed of the plane closure (verification.md sec. 1) and the element-size based dt.
double p_wave_speed(const Material& m, Plane plane);
// Mass scaling (numerics.inertia_strain_rate, docs/model.md "Mass scaling"): the skeleton's density
// times s = (r / eps_dot)^2 when the nominal rate eps_dot is below r, else 1. A run at eps_dot with
// mass x s is the run at r in time stretched by sqrt(s) for the skeleton, with the fluid in real time.
double mass_scale(double inertia_strain_rate_1_s, double strain_rate_1_s);
// The largest stable numerics.dt_safety for a pair damping ratio zeta (0: undamped or local).
double stable_dt_safety(double zeta);

}  // namespace hca
