#pragma once
// A test protocol (scene kind): everything that makes a sample a uniaxial compression test or a
// shear test, behind one seam. `scene.kind` picks a protocol once, from protocol_table().
//
// A protocol owns:
//   * the resolution and defaults of its own keys (ProtocolSpec::resolve, at the edge);
//   * the layout: the materials and the material of every element;
//   * its boundary groups and how each is driven over time, stage by stage (setup, after_step);
//   * the readings it reports (strain and stress in the loading sense);
//   * its stop rule, its series columns (name and value registered together), its derived
//     outcomes, its probe element and its profiles.
// The time step itself is generic (Simulation::step). A protocol is called once per step at most
// (after_step, reading, stop); never per pair or element.
//
// A kind owns its whole vocabulary (ProtocolSpec): its keys (registered by it, refused in every
// other kind), its parameter struct (a ProtocolParams held by the Scene, read only by its
// protocol), its default plane and the fluid conditions its surfaces allow, its statuses with
// their class, its derived layout (from the resolved scene alone, so that a report reads it for a
// stored run), and its sample geometry. Nothing outside engine/protocols/ names a kind.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string_view>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/lattice.hpp"
#include "engine/material.hpp"
#include "engine/params.hpp"
#include "engine/scene.hpp"

namespace hca {

class Simulation;
struct SceneReader;

// How a run's status counts (sweep/ reads this, never a status's name; the store keeps it beside
// the status, column runs.status_class):
//   finished    the run ended with a result: fits take it (status "ok");
//   not_fitted  it ended at a limit (max_strain, max_time, ...): kept on resume, left out of fits;
//   failed      its numbers are no result: rerun by `hca sweep --rerun-failed`.
enum class StatusClass { finished, not_fitted, failed };
const char* status_class_name(StatusClass c);  // "finished", "not_fitted", "failed"

struct StatusSpec {
  const char* name;
  StatusClass cls;
  const char* meaning;
};

// A reading in the loading sense (compression positive in a compression test).
struct Reading {
  double strain = 0, stress = 0;
};

// One column of a run's series: its name and how to compute it, registered together.
struct SeriesColumn {
  std::string name;
  std::function<double(const Simulation&)> value;
};

// Pore pressure and mean stress along a probe line at one moment.
struct ProbeProfile {
  std::string label;              // "peak", "strain_0.001", ...
  double strain = 0, stress = 0;  // in the loading sense
  std::string coordinate = "x_m";  // what `x` holds (the line's coordinate)
  std::string strain_name, stress_name;  // the reading's (ProtocolSpec::strain_column, stress_column)
  std::vector<double> x, pressure, mean;  // m, Pa (absolute), Pa (tension positive)
};

// What the run loop knows when it asks a protocol whether to stop.
struct RunProgress {
  double peak_stress = 0;
  std::int64_t broken_pairs = 0;
};

struct StopDecision {
  bool stop = false;
  std::string status, message;
};

class Protocol {
 public:
  virtual ~Protocol() = default;
  virtual const char* kind() const = 0;

  // --- layout (set-up, before the pairs are built) ---
  virtual std::vector<Material> materials() const = 0;
  virtual std::uint16_t material_of(const Lattice&, std::size_t /*element*/) const { return 0; }
  // --- set-up after dt and the pairs: boundary groups, probe element, probe line ---
  virtual void setup(Simulation& sim) = 0;
  // --- stage by stage: after every step (may change the drives) ---
  virtual void after_step(Simulation&) {}

  // --- readings ---
  virtual Reading reading(const Simulation& sim) const = 0;
  virtual std::vector<SeriesColumn> series_columns(const Simulation& sim) const = 0;
  virtual std::int64_t steps_guess(const Simulation& sim) const = 0;  // for the series cadence
  virtual StopDecision stop(const Simulation& sim, const Reading& now,
                            const RunProgress& progress) const = 0;
  virtual nlohmann::json derived_outcomes() const = 0;  // from the parameters alone
  virtual nlohmann::json outcomes(const Simulation&) const { return nlohmann::json::object(); }
  virtual nlohmann::json derived(const Simulation&) const { return nlohmann::json::object(); }
  virtual std::uint32_t probe_element() const = 0;  // "the centre"
  virtual void take_profile(const Simulation& sim, ProbeProfile& p) const = 0;
  // Profiles the protocol took itself, at moments of its own (labels of its own, e.g. the shear
  // kind's "stage2_start" and "pre_peak"); the run stores them after the run loop's.
  virtual std::vector<ProbeProfile> own_profiles() const { return {}; }
};

// A scene kind's row of the table: its name and everything it owns.
struct ProtocolSpec {
  const char* kind;
  const char* doc;      // what the kind models (the scene.kind documentation)
  Plane default_plane;  // scene.plane when not given
  // The conditions fluid.boundary_bottom and fluid.boundary_top may take in this kind.
  std::vector<FluidFace> surface_faces;
  // Its own statuses, beyond the run loop's (run_statuses()).
  std::vector<StatusSpec> statuses;
  // The names of its reading (series columns and profile attributes), in the loading sense.
  const char* strain_column;
  const char* stress_column;
  // Registers the kind's own keys (ParamSpec::kind is set to the kind by the registry): a scene
  // of another kind that gives one is refused with a message naming the kind it belongs to.
  void (*add_keys)(std::vector<ParamSpec>& registry);
  // Reads sample.width, height, element_size and periodic_x with the kind's defaults.
  void (*resolve_sample)(SceneReader& reader, Scene& scene);
  // The defaults of the solid.* keys for this kind.
  Material (*solid_defaults)();
  const char* default_pore_volume_rule;
  // The largest inertia number eps_dot_eff H E / (c_P sigma_c) (wave transit over loading time,
  // H the sample's height) at which this kind's outcomes were measured quasi-static: a
  // mass-scaled run may take at most this (numerics.inertia_strain_rate; docs/model.md
  // "Mass scaling").
  double quasi_static_inertia_number;
  // The same for the first failure, which is quasi-static to a faster rate (engine/validity.hpp).
  double first_failure_inertia_number;
  // Whether a resolved scene record is driven at loading.strain_rate (the inertia limits apply).
  bool (*rate_driven)(const nlohmann::json& resolved);
  // Reads the protocol's own keys into the scene (Scene::loading's common part, its
  // ProtocolParams); throws InputError.
  void (*resolve)(SceneReader& reader, Scene& scene);
  // The kind's derived layout from a resolved scene record alone (Scene::resolved, or a stored
  // run's scene): what a report reads instead of re-deriving it. May be empty.
  nlohmann::json (*derived_layout)(const nlohmann::json& resolved);
  // The sample's lattice; nullptr: the rectangle make_hex_lattice(W, H, d, periodic_x).
  Lattice (*lattice)(const Scene& scene);
  std::unique_ptr<Protocol> (*make)(const Scene& scene);
};

// The columns every protocol's series carries after its readings: broken pairs and the energy
// ledger (kinetic, internal, external, damping work).
std::vector<SeriesColumn> common_series_columns();

// The table of scene kinds (name -> resolver and factory), in one place. Its first row is the
// default scene.kind.
const std::vector<ProtocolSpec>& protocol_table();
const ProtocolSpec& protocol_spec(const std::string& kind);  // throws std::logic_error if unknown

// Every status a run can end with: the run loop's own (ok, max_strain, max_time, max_steps,
// timeout, unstable, fluid_unconverged), sweep's "error" (the run threw), then every kind's.
const std::vector<StatusSpec>& run_statuses();
// The class of a status; nullopt for a name no run ends with ("pending", "running", unknown).
std::optional<StatusClass> status_class(std::string_view status);
// What a status means (StatusSpec::meaning); "an unknown status" for a name no run ends with.
std::string status_meaning(std::string_view status);
// The statuses of one class, in run_statuses() order.
std::vector<std::string> statuses_of(StatusClass c);

// The sample of a scene: the kind's lattice hook, or the rectangle.
Lattice sample_lattice(const Scene& scene);

// Derived values of a resolved scene record (a run's summary.json "scene", a stored run's scene):
// when wet, the solid's Poisson ratio and Biot coefficient (solid_poisson_ratio, solid_biot_a) and
// the fluid's feedback gain (fluid_feedback_gain, the "stress" pore-volume rule's
// K_fl a^2 beta/(phi0 K) in the scene's plane); and the kind's layout (ProtocolSpec::derived_layout).
// The run computes the same values with the same functions; reports read them from here.
nlohmann::json derived_values(const nlohmann::json& resolved);
// The solid's material of a resolved scene record (its given constants, derived).
Material solid_of(const nlohmann::json& resolved);

}  // namespace hca
