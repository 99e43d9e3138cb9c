// The shear protocol: its keys, layout, two stages, readings, stop rule, series and outcomes.
#include "engine/protocols/shear.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>

#include "engine/scene_reader.hpp"
#include "engine/simulation.hpp"

namespace hca {

namespace {
constexpr double kSettleMinTransits = 5, kSettleMaxTransits = 400;
constexpr double kSettleKinetic = 1e-6;   // kinetic / stored energy
constexpr double kSettleNormal = 1e-3;    // |sigma_N measured / target - 1|
constexpr double kBandBroken = 0.9;       // broken fraction of a row gap's pairs: fracture
// The layer's hardening h and initial yield stress Y0: the one setting of the identification scan
// (studies/shear-identification-96.toml; docs/results.md, "Shear: the paper's facts") at which the
// paper's pressure facts F1, F2, F3 and F5 all hold and every run ends in band fracture. On the
// layer's uniaxial diagram: yield at 0.5 sigma_c (Y0 = 0.5 sigma_c (1/sqrt(3) - beta/3) with the
// base sigma_c = 70 MPa, beta = 0.57), fracture at sigma_c after a plastic shear strain of 4.52 %
// (hca-model-4; before: h = 2 GPa and the solid's Y0 = 21.7 MPa, yield at 0.8 sigma_c, 0.27 %).
constexpr double kInterfaceHardening = 0.3e9;
constexpr double kInterfaceYield = 13.56e6;
constexpr const char* kKind = "shear";
constexpr const char* kStrain = "shear_strain";  // the reading's names
// The mass-scaling guard: the sample of Figs. 4-7 (L = 10 mm, c_P = 2901 m/s) at 50 1/s has
// 0.0369. Measured on the shear front's rate ladder 12.5-200 1/s at 96 row spacings (docs/model.md
// "Shear: the quasi-static limit"): up to 50 1/s tau_c and the first failure at k = 0 and at
// A' = 2 MPa stay within 0.5% of their 12.5 1/s values at h = 2 and 0.3 GPa; 100 1/s (0.074)
// moves tau_c by 0.68-0.85% at h = 2 GPa.
constexpr double kQuasiStaticInertiaNumber = 0.037;
// The first failure: within 0.15% of 12.5 1/s up to 100 1/s (0.0739) in every case of the front;
// 200 1/s (0.148) moves it by 0.79-0.86% at h = 2 GPa. 100 1/s, rounded up.
constexpr double kFirstFailureInertiaNumber = 0.074;
constexpr const char* kStress = "shear_stress_Pa";
constexpr const char* kStage1Failure = "stage1_failure";
constexpr const char* kDropWithoutBand = "drop_without_band";
// The row captures for the pre-peak profile: every factor 1.002 of shear strain from 1e-5, kept
// from 0.95 of the running peak strain; the one nearest 0.96 of the final peak strain is stored.
constexpr double kLadderStart = 1e-5, kLadderRatio = 1.002, kLadderKeep = 0.95, kPrePeakFraction = 0.96;
}  // namespace

ProtocolSpec ShearProtocol::spec() {
  return {kKind,
          "constrained shear of a fluid-saturated interface layer between elastic blocks (paper sec. 4)",
          Plane::strain,
          {FluidFace::drained, FluidFace::impermeable, FluidFace::held},
          {{kStage1Failure, StatusClass::failed,
            "pairs broke while the normal stress was applied, before any shear: no shear strength"},
           {kDropWithoutBand, StatusClass::not_fitted,
            "the shear stress fell below run.stop_drop_fraction of its peak without band fracture (90% of "
            "the pairs across one of the layer's row gaps broken): the stop is no shear strength"}},
          kStrain,
          kStress,
          &add_keys,
          &resolve_sample,
          &solid_defaults,
          "biot",
          kQuasiStaticInertiaNumber,
          kFirstFailureInertiaNumber,
          [](const nlohmann::json&) { return true; },  // always sheared at loading.strain_rate
          &resolve,
          &derived_layout,
          nullptr,  // the rectangle, periodic in x
          &make};
}

const char* ShearProtocol::kind() const { return kKind; }

const ShearParams& ShearParams::of(const Scene& scene) {
  assert(scene.kind == kKind && scene.protocol_params);
  return static_cast<const ShearParams&>(*scene.protocol_params);
}

void ShearProtocol::add_keys(std::vector<ParamSpec>& v) {
  using namespace keys;
  v.push_back(positive("sample.interface_width", "m",
                       "shear: L0, the interface layer's width (default 0.052 L; rounded to whole "
                       "rows)"));
  narrow(v, "at least half a row spacing (sqrt(3)/2) d, leaving at least 3 rows per block (rounded "
            "to whole rows)",
         {at("", {}, 5.208e-5, 9.531e-3, false, true)});
  v.push_back(nonneg("loading.normal_stress", "Pa",
                     "shear: sigma_N pressed on the surfaces in stage 1 and held (default 41.7e6)"));
  add_material(v, "interface");  // the layer; every key defaults to the solid's
}

ShearLayout ShearLayout::of(double height_m, double element_size_m, double interface_width_m) {
  ShearLayout l;
  l.rows = hex_lattice_rows(height_m, element_size_m);
  const double spacing = std::sqrt(3.0) / 2 * element_size_m;  // Lattice::row_spacing()
  l.layer_rows = std::max(1, int(std::lround(interface_width_m / spacing)));
  l.first_layer_row = (l.rows - l.layer_rows) / 2;
  l.width_fraction = double(l.layer_rows) / double(l.rows - 1);
  return l;
}

nlohmann::json ShearProtocol::derived_layout(const nlohmann::json& r) {
  const ShearLayout l = ShearLayout::of(r.at("sample.height").get<double>(), r.at("sample.element_size").get<double>(),
                                        r.at("sample.interface_width").get<double>());
  return {{"rows", l.rows},
          {"interface_first_row", l.first_layer_row},
          {"interface_rows", l.layer_rows},
          {"interface_width_fraction", l.width_fraction},
          {"interface_width_rounding", "round(L0 / row spacing), at least 1, centred"}};
}

void ShearProtocol::resolve_sample(SceneReader& g, Scene& s) {
  s.height_m = g.real("sample.height", 0.01);
  // model.md 10.11: L = 96 row spacings, L0 = 5 rows
  s.element_size_m = g.real("sample.element_size", s.height_m / (96 * std::sqrt(3.0) / 2));
  s.width_m = g.real("sample.width", 0.5 * s.height_m);
  s.periodic_x = g.boolean("sample.periodic_x", true);
  if (!s.periodic_x)
    throw InputError(g.where("sample.periodic_x"), "sample.periodic_x", "false",
                     "the shear scene is periodic in x (an infinite layer)",
                     "true, or leave the key out");
  if (s.width_m < 0.5 * s.height_m * (1 - 1e-9))
    throw InputError(g.where("sample.width"), "sample.width", fmt::format("{}", s.width_m),
                     "the period is shorter than half the height",
                     fmt::format("a period of at least L/2 = {} m", 0.5 * s.height_m));
}

Material ShearProtocol::solid_defaults() {
  Material m;  // the blocks: elastic and unbreakable; b = 1 (model.md 10.7)
  m.fracture = false;
  m.plasticity = false;
  m.pore_pressure_factor = 1.0;
  return m;
}

void ShearProtocol::resolve(SceneReader& g, Scene& s) {
  s.loading.strain_rate_1_s = g.real("loading.strain_rate", 1.0);
  auto params = std::make_shared<ShearParams>();
  ShearParams& p = *params;
  p.normal_stress_Pa = g.real("loading.normal_stress", 41.7e6);
  const double cp = p_wave_speed(s.solid, s.plane);
  const double scale = mass_scale(s.numerics.inertia_strain_rate_1_s, s.loading.strain_rate_1_s);
  s.loading.ramp_time_s = g.real("loading.ramp_time", 5 * s.height_m / cp * std::sqrt(scale));

  const double spacing = std::sqrt(3.0) / 2 * s.element_size_m;
  const int rows = hex_lattice_rows(s.height_m, s.element_size_m);
  p.interface_width_m = g.real("sample.interface_width", 0.052 * s.height_m);
  const double n_exact = p.interface_width_m / spacing;
  if (std::lround(n_exact) < 1)
    throw InputError(g.where("sample.interface_width"), "sample.interface_width",
                     fmt::format("{}", p.interface_width_m),
                     fmt::format("is under one row ({:.3g} row spacings of {:.4g} m)", n_exact, spacing),
                     fmt::format("at least {:.4g} m (half a row spacing rounds up to one row)",
                                 0.5 * spacing));
  if (std::lround(n_exact) > rows - 6)
    throw InputError(g.where("sample.interface_width"), "sample.interface_width",
                     fmt::format("{}", p.interface_width_m),
                     fmt::format("leaves fewer than 3 rows per block ({} rows in all)", rows),
                     fmt::format("at most {:.4g} m", (rows - 6) * spacing));

  Material layer = s.solid;  // every interface.* key defaults to the solid's ...
  layer.plasticity = true;   // ... except what makes it the interface (model.md 7.2, 10.6-10.8)
  layer.fracture = true;
  layer.pore_pressure_factor = 1.0;
  layer.hardening_modulus_Pa = kInterfaceHardening;
  layer.yield_stress_Pa = kInterfaceYield;
  p.interface = read_material_table(g, "interface", layer);
  s.protocol_params = std::move(params);
}

std::unique_ptr<Protocol> ShearProtocol::make(const Scene& scene) {
  return std::make_unique<ShearProtocol>(scene);
}

std::uint16_t ShearProtocol::material_of(const Lattice& L, std::size_t i) const {
  const ShearLayout l = ShearLayout::of(scene_.height_m, scene_.element_size_m, params_.interface_width_m);
  assert(l.rows == L.rows);
  return (L.row[i] >= l.first_layer_row && L.row[i] < l.first_layer_row + l.layer_rows) ? 1 : 0;
}

void ShearProtocol::setup(Simulation& sim) {
  const Lattice& L = sim.lattice();
  layout_ = ShearLayout::of(scene_.height_m, scene_.element_size_m, params_.interface_width_m);
  assert(layout_.rows == L.rows);
  L_ = L.platen_distance();
  period_ = L.period_x;
  transit_s_ = L_ / sim.p_wave_speed();
  BoundaryGroup top, bottom;
  top.name = "top";
  bottom.name = "bottom";
  const int mid = layout_.first_layer_row + layout_.layer_rows / 2;
  double best = 1e300;
  for (std::size_t i = 0; i < L.size(); ++i) {
    if (L.row[i] == 0) bottom.elements.push_back(std::uint32_t(i));
    if (L.row[i] == L.rows - 1) top.elements.push_back(std::uint32_t(i));
    if (L.row[i] == mid && std::abs(L.x[i] - 0.5 * period_) < best) {
      best = std::abs(L.x[i] - 0.5 * period_);
      centre_ = std::uint32_t(i);
    }
  }
  top.load_width_m = bottom.load_width_m = period_;
  top.love_arm_m = std::sqrt(3.0) / 4 * L.d;
  bottom.love_arm_m = -top.love_arm_m;
  const double ramp = scene_.loading.ramp_time_s, sn = params_.normal_stress_Pa;
  const SmoothRamp smooth{0, ramp};
  // stage 1: servo surfaces pressing with sigma_N (force per width on the group, +y), held in x
  top.y = AxisDrive::servo([sn, smooth](double t) { return -sn * smooth(t); });
  bottom.y = AxisDrive::servo([sn, smooth](double t) { return sn * smooth(t); });
  top.x = bottom.x = AxisDrive::velocity([](double) { return 0.0; });
  top.servo_gain_m_s_N = bottom.servo_gain_m_s_N =
      1 / (scene_.solid.density_kg_m3 * scene_.numerics.mass_scale * sim.p_wave_speed() * period_);
  top_ = sim.add_group(std::move(top));
  bottom_ = sim.add_group(std::move(bottom));
  next_check_s_ = ramp + transit_s_;
  // the pairs across each internal row gap of the layer, for the band criterion
  gap_pairs_.assign(std::max(0, layout_.layer_rows - 1), {});
  const auto& p = sim.pairs();
  for (std::size_t k = 0; k < p.size(); ++k) {
    const int lo = std::min(L.row[p.i[k]], L.row[p.j[k]]), hi = std::max(L.row[p.i[k]], L.row[p.j[k]]);
    const int g = lo - layout_.first_layer_row;
    if (hi == lo + 1 && g >= 0 && g < layout_.layer_rows - 1) gap_pairs_[g].push_back(std::uint32_t(k));
  }
}

double ShearProtocol::shear_stress(const Simulation& sim) const {
  const auto& g = sim.groups();
  return (g[top_].reaction_x_N - g[bottom_].reaction_x_N) / (2 * period_);
}

double ShearProtocol::normal_stress(const Simulation& sim) const {
  const auto& g = sim.groups();
  return (g[bottom_].reaction_y_N - g[top_].reaction_y_N) / (2 * period_);
}

double ShearProtocol::shear_strain(const Simulation& sim) const {
  if (stage_ < 2) return 0;
  const auto& g = sim.groups();
  return (g[top_].displacement_x_m - g[bottom_].displacement_x_m - offset_x_) / L_;
}

// Pore pressure and effective mean stress (sigma_mean + (P - P0)), averaged over the layer and
// over the blocks.
static nlohmann::json region_state(const Simulation& sim, int first, int n) {
  const auto& e = sim.elements();
  const auto& L = sim.lattice();
  const bool wet = !e.pore_pressure.empty(), strain = !e.szz.empty();
  const double P0 = sim.scene().fluid ? sim.scene().fluid->initial_pressure_Pa : 0.0;
  double s[2] = {0, 0}, p[2] = {0, 0}, c[2] = {0, 0};
  for (std::size_t i = 0; i < e.size(); ++i) {
    const int k = (L.row[i] >= first && L.row[i] < first + n) ? 0 : 1;
    const double P = wet ? e.pore_pressure[i] : P0;
    s[k] += (e.sxx[i] + e.syy[i] + (strain ? e.szz[i] : 0.0)) / 3 + (P - P0);
    p[k] += P;
    c[k] += 1;
  }
  nlohmann::json j = {{"layer_effective_mean_stress_Pa", s[0] / c[0]},
                      {"blocks_effective_mean_stress_Pa", s[1] / c[1]}};
  if (wet) {
    j["layer_pore_pressure_Pa"] = p[0] / c[0];
    j["blocks_pore_pressure_Pa"] = p[1] / c[1];
  }
  return j;
}

void ShearProtocol::start_shear(Simulation& sim) {
  const double t = sim.time(), ramp = scene_.loading.ramp_time_s;
  stage1_ = region_state(sim, layout_.first_layer_row, layout_.layer_rows);
  stage1_["stage1_duration_s"] = t;
  stage1_["stage1_relaxation_transits"] = (t - ramp) / transit_s_;
  stage1_["stage1_settled"] = (t - ramp) / transit_s_ < kSettleMaxTransits;
  stage1_["normal_stress_start_shear_Pa"] = normal_stress(sim);
  stage1_["stage1_kinetic_energy_J"] = sim.kinetic_energy();
  stage1_broken_ = std::int64_t(sim.broken_pairs());
  stage1_["stage1_broken_pairs"] = stage1_broken_;
  auto& g = sim.groups();
  const double V = scene_.loading.strain_rate_1_s * L_, t2 = t;
  const SmoothRamp smooth{t2, ramp};
  g[top_].y = g[bottom_].y = AxisDrive::velocity([](double) { return 0.0; });
  g[top_].x = AxisDrive::velocity([V, smooth](double tt) { return 0.5 * V * smooth(tt); });
  g[bottom_].x = AxisDrive::velocity([V, smooth](double tt) { return -0.5 * V * smooth(tt); });
  offset_x_ = g[top_].displacement_x_m - g[bottom_].displacement_x_m;
  if (const auto& f = scene_.fluid) {
    const auto& e = sim.elements();
    for (const auto& [face, group] : {std::pair{f->top, top_}, std::pair{f->bottom, bottom_}})
      if (face == FluidFace::held)
        for (const auto i : g[group].elements) sim.hold_pressure({i}, e.pore_pressure[i]);
  }
  if (scene_.fluid) capture(sim, stage2_start_, "stage2_start");
  next_capture_strain_ = kLadderStart;
  stage2_start_s_ = t;
  stage_ = 2;
}

void ShearProtocol::capture(const Simulation& sim, Moment& m, const char* label) const {
  m.rows.label = label;
  m.rows.strain = shear_strain(sim);
  m.rows.stress = shear_stress(sim);
  take_profile(sim, m.rows);
  const auto& e = sim.elements();
  const auto& L = sim.lattice();
  const int first = layout_.first_layer_row, last = first + layout_.layer_rows;
  double s = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < e.size(); ++i)
    if (L.row[i] < first || L.row[i] >= last) {
      s += e.pore_pressure[i];
      ++n;
    }
  m.blocks_pore_pressure_Pa = s / double(n);
}

const ProbeProfile* ShearProtocol::pre_peak() const {
  const ProbeProfile* best = nullptr;
  const double target = kPrePeakFraction * strain_at_peak_;
  for (const auto& p : ladder_)
    if (p.strain <= strain_at_peak_ && (!best || std::abs(p.strain - target) < std::abs(best->strain - target)))
      best = &p;
  return best;
}

std::vector<ProbeProfile> ShearProtocol::own_profiles() const {
  std::vector<ProbeProfile> v;
  if (!stage2_start_.rows.x.empty()) v.push_back(stage2_start_.rows);
  if (const ProbeProfile* p = pre_peak()) v.push_back(*p);
  return v;
}

double ShearProtocol::band_broken_fraction(const Simulation& sim) const {
  const auto& linked = sim.pairs().linked;
  double most = 0;
  for (const auto& gap : gap_pairs_) {
    std::size_t broken = 0;
    for (const auto k : gap) broken += linked[k] ? 0 : 1;
    if (!gap.empty()) most = std::max(most, double(broken) / double(gap.size()));
  }
  return most;
}

bool ShearProtocol::layer_fractured(const Simulation& sim) const {
  return band_broken_fraction(sim) >= kBandBroken;
}

void ShearProtocol::after_step(Simulation& sim) {
  if (stage_ == 1) {
    if (sim.time() < next_check_s_) return;
    next_check_s_ += transit_s_;
    const double relaxed = (sim.time() - scene_.loading.ramp_time_s) / transit_s_;
    const double ke = sim.kinetic_energy(), stored = std::abs(sim.energy().internal_work);
    const double target = params_.normal_stress_Pa;
    const bool normal_ok =
        target == 0 || std::abs(normal_stress(sim) / target - 1) < kSettleNormal;
    if ((relaxed >= kSettleMinTransits && ke <= kSettleKinetic * stored + 1e-15 && normal_ok) ||
        relaxed >= kSettleMaxTransits)
      start_shear(sim);
    return;
  }
  const double tau = shear_stress(sim), gamma = shear_strain(sim);
  if (tau > peak_tau_) {
    peak_tau_ = tau;
    normal_at_peak_ = normal_stress(sim);
    strain_at_peak_ = gamma;
    if (scene_.fluid) capture(sim, at_peak_, "peak");
  }
  if (gamma >= next_capture_strain_) {  // the strain ladder of the pre-peak profile
    ProbeProfile p;
    p.label = "pre_peak";
    p.strain = gamma;
    p.stress = tau;
    take_profile(sim, p);
    ladder_.push_back(std::move(p));
    next_capture_strain_ = gamma * kLadderRatio;
    const auto keep = std::find_if(ladder_.begin(), ladder_.end(),
                                   [&](const ProbeProfile& q) { return q.strain >= kLadderKeep * strain_at_peak_; });
    ladder_.erase(ladder_.begin(), keep);
  }
  if (sim.steps() % check_every_ == 0 && sim.broken_pairs() > 0 && !fractured_)
    fractured_ = layer_fractured(sim);
}

Reading ShearProtocol::reading(const Simulation& sim) const {
  return {shear_strain(sim), shear_stress(sim)};
}

std::vector<SeriesColumn> ShearProtocol::series_columns(const Simulation& sim) const {
  std::vector<SeriesColumn> c = {
      {kStrain, [this](const Simulation& s) { return shear_strain(s); }},
      {kStress, [this](const Simulation& s) { return shear_stress(s); }},
      {"normal_stress_Pa", [this](const Simulation& s) { return normal_stress(s); }},
      {"stage", [this](const Simulation&) { return double(stage_); }},
  };
  for (auto& col : common_series_columns()) c.push_back(std::move(col));
  if (sim.stages().fluid) {
    const std::uint32_t centre = centre_;
    c.push_back({"pore_pressure_centre_Pa",
                 [centre](const Simulation& s) { return s.elements().pore_pressure[centre]; }});
  }
  return c;
}

std::int64_t ShearProtocol::steps_guess(const Simulation& sim) const {
  const Material& m = params_.interface;
  const double gamma_guess = 1.5 * m.compressive_strength_Pa / m.shear_modulus_Pa;
  return std::int64_t((2 * scene_.loading.ramp_time_s + 10 * transit_s_) / sim.dt() +
                      gamma_guess / (scene_.loading.strain_rate_1_s * sim.dt()));
}

StopDecision ShearProtocol::stop(const Simulation& sim, const Reading& now, const RunProgress& pr) const {
  if (stage_ < 2) return {};
  const auto& lim = scene_.limits;
  // a sample damaged before it is sheared has no shear strength to give (docs/model.md): e.g. an
  // undrained layer whose stage-1 pore pressure takes it past its Drucker-Prager strength
  if (stage1_broken_ > 0)
    return {true, kStage1Failure,
            fmt::format("{} pairs broke while the normal stress was applied (stage 1), before any "
                        "shear: no shear strength", stage1_broken_)};
  if (fractured_)
    return {true, "ok",
            fmt::format("the layer fractured: {:.0f}% of the pairs across one of its row gaps broke",
                        100 * kBandBroken)};
  // a drop is a fracture only with the band: checked once more here (the band is checked every
  // check_every_ steps, the drop every step)
  if (pr.broken_pairs > 0 && now.stress < lim.stop_drop_fraction * pr.peak_stress) {
    const double band = band_broken_fraction(sim);
    if (band >= kBandBroken)
      return {true, "ok", fmt::format("shear stress fell below {} of its peak; the layer fractured", lim.stop_drop_fraction)};
    return {true, kDropWithoutBand,
            fmt::format("shear stress fell below {} of its peak without band fracture: at most {:.0f}% of the pairs "
                        "across one of the layer's row gaps broke (a band is {:.0f}%)",
                        lim.stop_drop_fraction, 100 * band, 100 * kBandBroken)};
  }
  if (now.strain >= lim.max_strain)
    return {true, "max_strain", fmt::format("reached run.max_strain = {}", lim.max_strain)};
  return {};
}

nlohmann::json ShearProtocol::derived_outcomes() const {
  nlohmann::json o = nlohmann::json::object();
  if (!scene_.fluid) return o;
  const double k = scene_.solid.permeability_m2, L = scene_.height_m;
  const double A = k > 0 ? scene_.fluid->viscosity_Pa_s * scene_.loading.strain_rate_1_s * L * L / (4 * k)
                         : INFINITY;
  o["a_fluid_shear_Pa"] = std::isfinite(A) ? nlohmann::json(A) : nlohmann::json(nullptr);
  return o;
}

// A moment's rows: the layer's centre row (the probe's) and its two edge rows, and the blocks.
void ShearProtocol::add_moment(nlohmann::json& o, const Moment& m, const char* tag) const {
  const auto& P = m.rows.pressure;
  if (P.empty()) return;
  const int first = layout_.first_layer_row, last = first + layout_.layer_rows - 1;
  const int mid = first + layout_.layer_rows / 2;
  o[fmt::format("layer_centre_pore_pressure_{}_Pa", tag)] = P[mid];
  o[fmt::format("layer_bottom_edge_pore_pressure_{}_Pa", tag)] = P[first];
  o[fmt::format("layer_top_edge_pore_pressure_{}_Pa", tag)] = P[last];
  o[fmt::format("blocks_pore_pressure_{}_Pa", tag)] = m.blocks_pore_pressure_Pa;
}

nlohmann::json ShearProtocol::outcomes(const Simulation& sim) const {
  nlohmann::json o = stage1_;
  o["normal_stress_at_peak_Pa"] = normal_at_peak_;
  o["layer_band_broken_fraction"] = band_broken_fraction(sim);
  o["layer_fractured"] = fractured_ || layer_fractured(sim);
  add_moment(o, stage2_start_, "stage2_start");
  add_moment(o, at_peak_, "at_peak");
  // the rows' effective mean stress (sigma_mean + (P - P0), sigma_zz included) at 0.96 of the
  // peak strain
  if (const ProbeProfile* p = pre_peak()) {
    const double P0 = scene_.fluid ? scene_.fluid->initial_pressure_Pa : 0.0;
    const int first = layout_.first_layer_row, last = first + layout_.layer_rows - 1;
    const int mid = first + layout_.layer_rows / 2;
    auto eff = [&](int r) { return p->mean[r] + (p->pressure[r] - P0); };
    o["pre_peak_profile_strain"] = p->strain;
    o["layer_centre_effective_mean_stress_pre_peak_Pa"] = eff(mid);
    o["layer_bottom_edge_effective_mean_stress_pre_peak_Pa"] = eff(first);
    o["layer_top_edge_effective_mean_stress_pre_peak_Pa"] = eff(last);
  }
  return o;
}

nlohmann::json ShearProtocol::derived(const Simulation& sim) const {
  const Lattice& L = sim.lattice();
  nlohmann::json j = derived_layout(scene_.resolved);
  j.update(nlohmann::json{{"elements_per_row", L.per_row},
          {"period_m", L.period_x},
          {"height_between_surfaces_m", L.platen_distance()},
          {"ramp_time_s", scene_.loading.ramp_time_s},
          {"wave_transit_s", L.platen_distance() / sim.p_wave_speed()},
          {"shear_velocity_m_s", scene_.loading.strain_rate_1_s * L.platen_distance()},
          {"stage1_rule", fmt::format("at least {} transits after the ramp, kinetic energy below "
                                      "{} of the stored energy, normal stress within {} of "
                                      "sigma_N; at most {} transits",
                                      kSettleMinTransits, kSettleKinetic, kSettleNormal,
                                      kSettleMaxTransits)}});
  return j;
}

// Profiles across the layer: pore pressure and mean stress averaged over each row, against y.
void ShearProtocol::take_profile(const Simulation& sim, ProbeProfile& p) const {
  const auto& e = sim.elements();
  const auto& L = sim.lattice();
  const bool wet = !e.pore_pressure.empty(), strain = !e.szz.empty();
  std::vector<double> y(L.rows, 0), P(L.rows, 0), m(L.rows, 0), c(L.rows, 0);
  for (std::size_t i = 0; i < e.size(); ++i) {
    const int r = L.row[i];
    y[r] += e.y[i];
    P[r] += wet ? e.pore_pressure[i] : 0.0;
    m[r] += (e.sxx[i] + e.syy[i] + (strain ? e.szz[i] : 0.0)) / 3;
    c[r] += 1;
  }
  p.coordinate = "y_m";  // the row's mean height
  p.strain_name = kStrain;
  p.stress_name = kStress;
  p.x.resize(L.rows);
  p.pressure.resize(L.rows);
  p.mean.resize(L.rows);
  for (int r = 0; r < L.rows; ++r) {
    p.x[r] = y[r] / c[r];
    p.pressure[r] = P[r] / c[r];
    p.mean[r] = m[r] / c[r];
  }
}

}  // namespace hca
