// The shear scene (engine/protocols/shear.*): stage 1 settles at sigma_N, an elastic sample
// carries G gamma, a brittle dry layer fails where eq. 7 says, the undrained brittle branch
// matches the continuum limit of model.md 11c item 16, and bad input is refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <fmt/format.h>

#include "engine/protocols/shear.hpp"
#include "engine/run.hpp"
#include "tests/engine/scene_helpers.hpp"

using namespace hca;

namespace {

// L = 10 mm at 48 row spacings (49 rows, 3 interface rows, 1029 elements): the tests' resolution
Scene shear_scene(std::initializer_list<std::string> extra, bool wet = false) {
  std::vector<std::string> sets = {"scene.kind=shear", "sample.height=0.01",
                                   "sample.element_size=0.00024", "loading.strain_rate=25"};
  if (wet) {
    sets.push_back("fluid.viscosity=1e-3");
    sets.push_back("solid.permeability=0");
  }
  for (const auto& s : extra) sets.push_back(s);
  ParamSet p;
  p.file = "<test>";
  for (const auto& s : sets) apply_override(p, s, "<test>");
  return resolve_scene(p);
}

// tau at failure of a uniform plane-strain layer pre-loaded in uniaxial strain by sigma_N
// (sigma_yy = -sigma_N, sigma_xx = sigma_zz = -sigma_N nu/(1 - nu)), sheared elastically:
// sigma_DP(tau) = sigma_c (eq. 7 with P = 0)
double eq7_tau(double sigma_N, double nu, double lambda, double sigma_c) {
  const double sxx = -sigma_N * nu / (1 - nu), m = -sigma_N * (1 + nu) / (3 * (1 - nu));
  const double a = sxx - m, b = -sigma_N - m;
  const double seq = (sigma_c - 1.5 * (lambda - 1) * m) / (0.5 * (lambda + 1));
  return std::sqrt(seq * seq / 3 - 0.5 * (2 * a * a + b * b));
}

}  // namespace

TEST(Shear, LayoutIsAWholeNumberOfCentredRows) {
  const Scene s = shear_scene({});
  Simulation sim(s);
  const auto d = sim.derived();
  EXPECT_EQ(d["rows"].get<int>(), 49);
  EXPECT_EQ(d["interface_rows"].get<int>(), 3);  // L0 = 0.052 L = 2.5 row spacings -> 3
  EXPECT_EQ(d["interface_first_row"].get<int>(), 23);
  const auto& e = sim.elements();
  const auto& L = sim.lattice();
  for (std::size_t i = 0; i < e.size(); ++i)
    EXPECT_EQ(e.material[i], (L.row[i] >= 23 && L.row[i] < 26) ? 1 : 0);
  EXPECT_TRUE(sim.materials()[1].plasticity);
  EXPECT_FALSE(sim.materials()[0].fracture);
  EXPECT_TRUE(sim.stages().plasticity);
  EXPECT_TRUE(sim.stages().plane_strain);
}

// Elastic everywhere: after stage 1 (sigma_N held) the surfaces shear the sample; tau = G gamma
// within 1% (measured +0.13%: the geometric nonlinearity of the pairs and the ramp's lag), and
// the normal stress stays at its stage-1 value within 1% (measured < 0.01%).
TEST(Shear, ElasticSampleCarriesGGamma) {
  const Scene s = shear_scene({"interface.plasticity=false", "interface.fracture=false",
                               "run.max_strain=0.002"});
  const auto r = run_scene(s);
  ASSERT_EQ(r.status, "max_strain") << r.message;
  const auto& cols = r.series.columns;
  auto col = [&](const char* name) {
    return std::size_t(std::find(cols.begin(), cols.end(), name) - cols.begin());
  };
  const auto& last = r.series.rows.back();
  const double gamma = last[col("shear_strain")], tau = last[col("shear_stress_Pa")];
  const double G = s.solid.shear_modulus_Pa;
  std::printf("elastic shear: tau / (G gamma) = %.5f at gamma = %.4g\n", tau / (G * gamma), gamma);
  EXPECT_NEAR(tau / (G * gamma), 1.0, 0.01);
  const double sn0 = r.outcomes["normal_stress_start_shear_Pa"].get<double>();
  EXPECT_NEAR(sn0 / 41.7e6, 1.0, 1e-3);  // stage 1 settled at sigma_N
  EXPECT_TRUE(r.outcomes["stage1_settled"].get<bool>());
  EXPECT_NEAR(last[col("normal_stress_Pa")] / sn0, 1.0, 0.01);
}

// A dry brittle layer (plasticity off): tau_c from eq. 7 for the stage-1 stress state. Measured
// +0.01% (peak) at this resolution and rate; the tolerance 0.5% is the rate effect on the peak
// (0.18% when the rate is halved) with a margin (the issue asks 2%).
TEST(Shear, DryBrittleLayerFailsWhereEq7Says) {
  const Scene s = shear_scene({"interface.plasticity=false"});
  const auto r = run_scene(s);
  ASSERT_EQ(r.status, "ok") << r.message;
  const Material& m = ShearParams::of(s).interface;
  const double expected = eq7_tau(41.7e6, m.poisson_ratio, m.strength_ratio, m.compressive_strength_Pa);
  const double tau_c = r.outcomes["strength_Pa"].get<double>();
  std::printf("dry layer: tau_c = %.4f MPa, eq. 7 %.4f MPa\n", tau_c / 1e6, expected / 1e6);
  EXPECT_NEAR(tau_c / expected, 1.0, 0.005);
  EXPECT_TRUE(r.outcomes["layer_fractured"].get<bool>()) << "the band criterion fired";
}

// Undrained (k = 0), biot rule, b = 1: in the brittle branch the layer reaches sigma_c before it
// yields, at the continuum limit's shear stress (model.md 11c item 16: 20.8, 21.6 and 22.9 MPa at
// sigma_N = 2, 5 and 10 MPa), within 2%. The limit's layer has the base yield stress Y = 21.7 MPa
// (the identified default, 13.56 MPa, yields first at every sigma_N: no brittle branch).
TEST(Shear, UndrainedBrittleBranchMatchesTheContinuumLimit) {
  const double sigma_N[] = {2e6, 5e6, 10e6}, continuum[] = {20.8e6, 21.6e6, 22.9e6};
  for (int k = 0; k < 3; ++k) {
    const Scene s = shear_scene({"loading.normal_stress=" + std::to_string(sigma_N[k]), "interface.yield_stress=21.7e6"}, true);
    ASSERT_TRUE(s.fluid->biot_rule) << "the shear scene's default rule";
    const auto r = run_scene(s);
    ASSERT_EQ(r.status, "ok") << r.message;
    const double ff = r.outcomes["first_failure_stress_Pa"].get<double>();
    std::printf("undrained brittle: sigma_N = %.0f MPa, first failure %.3f MPa (continuum %.1f)\n",
                sigma_N[k] / 1e6, ff / 1e6, continuum[k] / 1e6);
    EXPECT_NEAR(ff / continuum[k], 1.0, 0.02);
  }
}

TEST(Shear, BadInputIsRefused) {
  auto error_of = [](std::initializer_list<std::string> sets) -> std::string {
    try {
      shear_scene(sets);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(error_of({"sample.interface_width=0.0098"}).find("fewer than 3 rows per block"),
            std::string::npos);
  EXPECT_NE(error_of({"sample.interface_width=0.00005"}).find("under one row"), std::string::npos);
  EXPECT_NE(error_of({"sample.width=0.002"}).find("at least L/2"), std::string::npos);
  EXPECT_NE(error_of({"sample.periodic_x=false"}).find("periodic"), std::string::npos);
  EXPECT_NE(error_of({"loading.normal_stress=-1e6"}).find("loading.normal_stress"), std::string::npos);
  EXPECT_NE(error_of({"loading.mode=force"}).find("uniaxial scene"), std::string::npos);
  // and the shear keys in a uniaxial scene
  try {
    test::scene_of({"interface.yield_stress=30e6"});
    ADD_FAILURE() << "interface.* accepted in a uniaxial scene";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("shear scene"), std::string::npos);
  }
}

// The interface's uniaxial compression diagram (docs/model.md, the choice of its hardening):
// plane stress, dry, the layer's material as a uniaxial sample. It leaves the elastic line where
// sigma (1/sqrt(3) - beta/3) = Y0 (the default Y0 = 13.56 MPa with beta = 0.57: 35.0 MPa, 0.5
// sigma_c) and fails at sigma_c after hardening with the default h = 0.3 GPa (a plastic shear
// strain of 4.52 %). W/d = 14 (element size 0.714 mm, 1.1 s; W/d = 20 took 3 s for the same
// facts). Measured: yield 35.08 and peak 70.15 MPa (70.05 at W/d = 20, 70.88 at W/d = 10; before
// the identification, Y0 = 21.7 MPa and h = 2 GPa: 56.3 and 69.8 MPa); tolerance 1%.
TEST(Shear, InterfaceUniaxialDiagramYieldsAtY0AndFailsAtSigmaC) {
  const Material m = ShearParams::of(shear_scene({})).interface;
  auto num = [](double v) { return std::to_string(v); };
  const Scene s = test::scene_of(
      {"sample.element_size=0.000714", "loading.strain_rate=25", "solid.plasticity=true", "run.max_strain=0.2",
       "solid.hardening_modulus=" + num(m.hardening_modulus_Pa),
       "solid.yield_stress=" + num(m.yield_stress_Pa),
       "solid.internal_friction=" + num(m.internal_friction), "solid.dilatancy=" + num(m.dilatancy)});
  const auto r = run_scene(s);
  ASSERT_EQ(r.status, "ok") << r.message;
  const auto& cols = r.series.columns;
  const auto ie = std::size_t(std::find(cols.begin(), cols.end(), "axial_strain") - cols.begin());
  const auto is = std::size_t(std::find(cols.begin(), cols.end(), "axial_stress_Pa") - cols.begin());
  double yield = 0;
  for (const auto& row : r.series.rows)
    if (row[is] > 1e6 && row[is] < 0.995 * m.young_modulus_Pa * row[ie]) {
      yield = row[is];
      break;
    }
  const double peak = r.outcomes["strength_Pa"].get<double>(), sc = m.compressive_strength_Pa;
  std::printf("interface diagram: yield %.2f MPa (Y0 / (1/sqrt(3) - beta/3) = %.2f), peak %.2f MPa\n",
              yield / 1e6, m.yield_stress_Pa / (1 / std::sqrt(3.0) - m.internal_friction / 3) / 1e6, peak / 1e6);
  const double yield_expected = m.yield_stress_Pa / (1 / std::sqrt(3.0) - m.internal_friction / 3);
  EXPECT_NEAR(yield / yield_expected, 1.0, 0.01);
  EXPECT_NEAR(peak / sc, 1.0, 0.01);
}

// Fig. 4's two branches and the rate collapse at equal A' (two rates 4x apart) are tested on the
// quick shear studies end to end: tests/study/test_shear_quick.py (ctest study_shear_quick).

// Filtration stability under the "stress" rule in plane strain, where its fixed-strain feedback is
// strongest (g = 0.74, model.md 11b item 13): the explicit sub-steps are sized by (1 - g) x bound
// and carry the feedback. The unstable mode would be a period-2 oscillation of the outer
// elements, capped by the P >= 0 floor: here the pressure of the surface rows must change
// smoothly from step to step (its step-to-step change reverses sign in under 5% of the steps)
// and never reach the floor. A' = 20 MPa, after the pre-load, through the first 2000 shear steps.
TEST(Shear, StressRuleFiltrationHasNoPeriodTwoOscillation) {
  const double perm = 1e-3 * 25 * 0.01 * 0.01 / (4 * 20e6);
  const Scene s = shear_scene({"fluid.viscosity=1e-3", fmt::format("solid.permeability={}", perm),
                               "fluid.pore_volume_rule=stress"});
  Simulation sim(s);
  ASSERT_TRUE(sim.stages().filtration);
  ASSERT_FALSE(sim.stages().implicit_filtration);
  auto& proto = dynamic_cast<ShearProtocol&>(sim.protocol());
  while (proto.stage() < 2) {
    sim.step();
    proto.after_step(sim);
  }
  const auto& top = sim.group("top").elements;
  const auto& bottom = sim.group("bottom").elements;
  const auto& e = sim.elements();
  std::vector<double> prev, prev_change;
  std::int64_t reversals = 0, changes = 0;
  for (int n = 0; n < 2000; ++n) {
    sim.step();
    proto.after_step(sim);
    std::vector<double> now;
    for (const auto* row : {&top, &bottom})
      for (const auto i : *row) now.push_back(e.pore_pressure[i]);
    if (!prev.empty()) {
      std::vector<double> change(now.size());
      for (std::size_t k = 0; k < now.size(); ++k) change[k] = now[k] - prev[k];
      if (!prev_change.empty())
        for (std::size_t k = 0; k < now.size(); ++k) {
          if (std::abs(change[k]) < 1e-3 || std::abs(prev_change[k]) < 1e-3) continue;  // still
          ++changes;
          reversals += (change[k] > 0) != (prev_change[k] > 0);
        }
      prev_change = change;
    }
    prev = now;
  }
  std::printf("stress rule, plane strain: %lld sign reversals in %lld step-to-step changes; "
              "floored elements %lld\n", (long long)reversals, (long long)changes,
              (long long)sim.fluid_ledger().ever_floored);
  EXPECT_GT(changes, 1000);
  EXPECT_LT(double(reversals), 0.05 * double(changes));
  EXPECT_EQ(sim.fluid_ledger().ever_floored, 0);
}
