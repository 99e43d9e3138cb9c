#pragma once
// Constrained shear of a fluid-saturated elastic-plastic interface layer between elastic blocks
// (paper sec. 4, model.md 7.2): plane strain, periodic in x with period sample.width, height
// L = sample.height, a layer of sample.interface_width (L0, a whole number of rows) in the middle.
//
// Layout: material 0 = the blocks (solid.*: elastic, unbreakable by default), material 1 = the
// layer (interface.*, each key defaulting to the solid's, with plasticity and fracture on, b = 1,
// and the hardening h = 0.3 GPa and yield stress Y0 = 13.56 MPa identified from the paper's
// pressure facts, docs/results.md). Pairs across the layer's faces mix the two materials
// (docs/model.md): they are elastic and unbreakable because the blocks are.
// Boundary groups: the bottom row ("bottom") and the top row ("top"), rigid surfaces bonded to the
// sample (held in x), Love arm sqrt(3) d / 4.
// Stage 1 (pre-load): both surfaces are servo-controlled rigid bodies in y (engine/boundary.hpp)
//   pressing with sigma_N, ramped over loading.ramp_time, then held while the sample relaxes: the
//   stage ends when at least 5 P-wave transits L/c_P have passed since the ramp, the kinetic
//   energy is below 1e-6 of the stored energy and the normal stress is within 0.1% of sigma_N
//   (checked once per transit); at most 400 transits.
// Stage 2 (shear): the surfaces stop in y (L fixed) and move in x, top +V/2, bottom -V/2,
//   V = strain_rate L, after a sinusoidal ramp of loading.ramp_time. A held fluid face
//   (fluid.boundary_top/bottom = "held") keeps the pore pressure its row has at that moment.
// Readings: shear strain = relative x displacement of the surfaces since stage 2 / L; shear
// stress tau = (x reaction of top - bottom) / (2 period); normal stress likewise in y
// (compression positive). Stop: the layer fractured, 90% of the linked pairs crossing one of its
// internal row gaps broken (a through-going band; checked every 50 steps and once more at a stop)
// (status ok); after the first broken pair, tau below run.stop_drop_fraction of its peak: ok with
// the band, drop_without_band without it (not fitted); run.max_strain (max_strain).
// Records for the paper's facts (docs/results.md, "Verdict rules"): the layer's centre and edge
// rows and the blocks at the start of stage 2 and at the peak (pore pressure), and the rows'
// effective mean stress at 0.96 of the peak strain (rows captured on a strain ladder of ratio
// 1.002; profiles "stage2_start" and "pre_peak").
#include <memory>

#include "engine/protocol.hpp"
#include "engine/scene.hpp"

namespace hca {

struct SceneReader;

// The shear kind's own parameters.
struct ShearParams : ProtocolParams {
  Material interface;              // the layer's material (interface.* over solid.*)
  double interface_width_m = 0;    // L0 as given (the layer is a whole number of rows)
  double normal_stress_Pa = 0;     // sigma_N on the surfaces (compression positive)
  static const ShearParams& of(const Scene& scene);  // the scene must be of this kind
};

// The layer's place in the lattice, from H, d and L0 alone: rows = make_hex_lattice's row count,
// the layer round(L0 / row spacing) rows (at least 1), centred; width fraction = layer rows over
// the rows between the surfaces (rows - 1).
struct ShearLayout {
  int rows = 0, first_layer_row = 0, layer_rows = 0;
  double width_fraction = 0;
  static ShearLayout of(double height_m, double element_size_m, double interface_width_m);
};

class ShearProtocol : public Protocol {
 public:
  explicit ShearProtocol(const Scene& scene) : scene_(scene), params_(ShearParams::of(scene)) {}
  static ProtocolSpec spec();  // the kind's row of protocol_table()
  static void add_keys(std::vector<ParamSpec>& registry);
  static void resolve_sample(SceneReader& reader, Scene& scene);
  static Material solid_defaults();
  static void resolve(SceneReader& reader, Scene& scene);
  static nlohmann::json derived_layout(const nlohmann::json& resolved);
  static std::unique_ptr<Protocol> make(const Scene& scene);

  const char* kind() const override;
  std::vector<Material> materials() const override { return {scene_.solid, params_.interface}; }
  std::uint16_t material_of(const Lattice& L, std::size_t i) const override;
  void setup(Simulation& sim) override;
  void after_step(Simulation& sim) override;
  Reading reading(const Simulation& sim) const override;
  std::vector<SeriesColumn> series_columns(const Simulation& sim) const override;
  std::int64_t steps_guess(const Simulation& sim) const override;
  StopDecision stop(const Simulation& sim, const Reading& now,
                    const RunProgress& progress) const override;
  nlohmann::json derived_outcomes() const override;
  nlohmann::json outcomes(const Simulation& sim) const override;
  nlohmann::json derived(const Simulation& sim) const override;
  std::uint32_t probe_element() const override { return centre_; }
  void take_profile(const Simulation& sim, ProbeProfile& p) const override;
  std::vector<ProbeProfile> own_profiles() const override;

  int stage() const { return stage_; }
  double shear_stress(const Simulation& sim) const;   // Pa
  double normal_stress(const Simulation& sim) const;  // Pa, compression positive
  double shear_strain(const Simulation& sim) const;

 private:
  void start_shear(Simulation& sim);
  double band_broken_fraction(const Simulation& sim) const;  // the most broken layer row gap
  bool layer_fractured(const Simulation& sim) const;
  // The layer's rows and the blocks at one moment (pore pressure absolute, mean stress tension
  // positive).
  struct Moment {
    ProbeProfile rows;
    double blocks_pore_pressure_Pa = 0;
  };
  void capture(const Simulation& sim, Moment& m, const char* label) const;
  const ProbeProfile* pre_peak() const;  // the ladder's capture nearest 0.96 of the peak strain
  void add_moment(nlohmann::json& o, const Moment& m, const char* tag) const;

  Scene scene_;
  ShearParams params_;
  ShearLayout layout_;
  std::size_t top_ = 0, bottom_ = 0;
  std::uint32_t centre_ = 0;
  double L_ = 0, period_ = 0, transit_s_ = 0;
  int stage_ = 1;
  double next_check_s_ = 0, stage2_start_s_ = 0, offset_x_ = 0;
  std::int64_t check_every_ = 50;
  bool fractured_ = false;
  std::int64_t stage1_broken_ = 0;  // pairs broken while the normal stress was applied
  std::vector<std::vector<std::uint32_t>> gap_pairs_;  // pairs across each internal layer row gap
  nlohmann::json stage1_ = nlohmann::json::object();  // the state at the end of stage 1
  double peak_tau_ = 0, normal_at_peak_ = 0, strain_at_peak_ = 0;
  Moment stage2_start_, at_peak_;
  std::vector<ProbeProfile> ladder_;  // row profiles on the strain ladder, from 0.95 of the peak strain
  double next_capture_strain_ = 0;
};

}  // namespace hca
