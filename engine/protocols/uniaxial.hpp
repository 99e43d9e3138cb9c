#pragma once
// Uniaxial compression (or tension) of a rectangular sample (paper sec. 3, model.md 7.1).
//
// Layout: one material (`solid.*`). Boundary groups: the bottom platen row ("bottom", y velocity
// 0) and the top platen row ("top"), both free in x (frictionless) or held in x (bonded), each
// with the Love arm sqrt(3) d / 4 of its row (model.md 11.4). The top is driven by
// loading.mode:
//   velocity  prescribed y velocity, a sinusoidal ramp to -V = -strain_rate x L0 (compression)
//   stress    a traction on the top row's face, ramped to the target and held
//   force     a rigid platen under a servo-controlled force (engine/boundary.hpp), ramped to
//             loading.target_stress over loading.ramp_time and held
// Readings: axial strain = (top - bottom displacement) / L0 (L0 = distance of the platen rows),
// axial stress = (top - bottom reaction) / (2 x load width), both in the loading sense. The probe
// element is the one nearest the sample's centre; profiles run along the mid-height row.
// Stop: the stress has fallen below run.stop_drop_fraction of its peak after the first pair broke
// (status ok), or the axial strain reached run.max_strain (status max_strain).
#include <memory>

#include "engine/protocol.hpp"
#include "engine/scene.hpp"

namespace hca {

struct SceneReader;

// velocity: the top platen row moves at V(t); stress: a traction on the top row's face; force: the
// top platen is a rigid body under a servo-controlled force (engine/boundary.hpp)
enum class LoadingMode { velocity, stress, force };

// The uniaxial kind's own parameters (loading.mode, target_stress, direction, platen).
struct UniaxialParams : ProtocolParams {
  LoadingMode mode = LoadingMode::velocity;
  double target_stress_Pa = 0;  // stress and force modes: magnitude, in the loading sense
  int sign = -1;                // -1 compression (top platen moves down), +1 tension
  bool bonded_platens = false;
  static const UniaxialParams& of(const Scene& scene);  // the scene must be of this kind
};

class UniaxialProtocol : public Protocol {
 public:
  explicit UniaxialProtocol(const Scene& scene) : scene_(scene), params_(UniaxialParams::of(scene)) {}
  static ProtocolSpec spec();  // the kind's row of protocol_table()
  static void add_keys(std::vector<ParamSpec>& registry);
  static void resolve_sample(SceneReader& reader, Scene& scene);
  static Material solid_defaults() { return Material{}; }
  static void resolve(SceneReader& reader, Scene& scene);
  static std::unique_ptr<Protocol> make(const Scene& scene);

  const char* kind() const override;
  std::vector<Material> materials() const override { return {scene_.solid}; }
  void setup(Simulation& sim) override;
  Reading reading(const Simulation& sim) const override;
  std::vector<SeriesColumn> series_columns(const Simulation& sim) const override;
  std::int64_t steps_guess(const Simulation& sim) const override;
  StopDecision stop(const Simulation& sim, const Reading& now,
                    const RunProgress& progress) const override;
  nlohmann::json derived_outcomes() const override;
  nlohmann::json derived(const Simulation& sim) const override;
  std::uint32_t probe_element() const override { return centre_; }
  void take_profile(const Simulation& sim, ProbeProfile& p) const override;

  // tension-positive readings (the tests' view)
  double strain_yy(const Simulation& sim) const;     // platen displacement / L0
  double sigma_yy(const Simulation& sim) const;      // from the platen reactions (Pa)
  double strain_xx_mid(const Simulation& sim) const; // mid-height row, from its end elements
  double platen_velocity_final(const Simulation& sim) const;  // |V| = strain_rate x L0 (m/s)
  const std::vector<std::uint32_t>& mid_row() const { return mid_row_; }  // sorted by x

 private:
  Scene scene_;
  UniaxialParams params_;
  std::size_t top_ = 0, bottom_ = 0;  // group indices
  std::vector<std::uint32_t> mid_row_;
  std::uint32_t centre_ = 0;
};

}  // namespace hca
