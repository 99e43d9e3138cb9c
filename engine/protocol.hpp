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
#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/lattice.hpp"
#include "engine/material.hpp"

namespace hca {

class Simulation;
struct Scene;
struct SceneReader;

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
  std::string strain_name = "axial_strain", stress_name = "axial_stress_Pa";  // the reading's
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
};

struct ProtocolSpec {
  const char* kind;
  // Reads sample.width, height, element_size and periodic_x with the kind's defaults.
  void (*resolve_sample)(SceneReader& reader, Scene& scene);
  // The defaults of the solid.* keys for this kind.
  Material (*solid_defaults)();
  const char* default_pore_volume_rule;
  // Reads the protocol's own keys (loading.*, its materials) into the scene; throws InputError.
  void (*resolve)(SceneReader& reader, Scene& scene);
  std::unique_ptr<Protocol> (*make)(const Scene& scene);
};

// The columns every protocol's series carries after its readings: broken pairs and the energy
// ledger (kinetic, internal, external, damping work).
std::vector<SeriesColumn> common_series_columns();

// The table of scene kinds (name -> resolver and factory), in one place.
const std::vector<ProtocolSpec>& protocol_table();
const ProtocolSpec& protocol_spec(const std::string& kind);  // throws std::logic_error if unknown

}  // namespace hca
