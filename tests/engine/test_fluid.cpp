// The pore fluid against nature: conservation, pressure diffusion, consolidation, the undrained
// and drained limits, and the agreement of the two filtration schemes.
#include <gtest/gtest.h>

#include <cstdio>

#include <cmath>
#include <numbers>

#include "engine/laws/pore_fluid.hpp"
#include "engine/run.hpp"
#include "scene_helpers.hpp"

using namespace hca;

namespace {

Scene wet(std::initializer_list<std::string> extra) { return test::wet_scene(extra); }

// The element law of the base material in plane strain (K_eff = K, beta_eff = 1).
law::PoreFluidElement base_law(const Material& m, bool biot_rule) {
  return {m.bulk_modulus_Pa, m.grain_bulk_modulus_Pa, m.shear_modulus_Pa, m.lame_lambda_Pa,
          m.biot_a, m.bulk_modulus_Pa, 1.0, 2.2e9, 1000, 0.1e6, biot_rule, false};
}

double strength(const Scene& s) {
  const RunResult r = run_scene(s);
  EXPECT_EQ(r.status, "ok") << r.message;
  return r.outcomes["strength_Pa"].is_number() ? r.outcomes["strength_Pa"].get<double>() : NAN;
}

}  // namespace

TEST(PoreFluidLaw, UndrainedPressureOfTheStressRule) {
  // Uniaxial plane stress at fixed mass, linearised: dP = (K_fl/phi)(1/K - 1/Ks) sigma / 3 for a
  // total mean stress change -sigma/3 (verification.md sec. 4). Tolerance 1e-3: the exact
  // equation of state rho = m/V_pore adds the second-order term dV/V = 5e-6 here.
  Material m;
  m.derive();
  const auto pf = base_law(m, false);
  // choose tr2 so that d sigma_mean = -1 MPa / 3 after the feedback (plane strain closure here)
  const double V = 1.0, phi = 0.1, m0 = 1000 * phi * V;
  const double g = 2.2e9 * m.biot_a * m.biot_a / (phi * m.bulk_modulus_Pa);
  const double dmean = -1e6 / 3;
  const double dP_lin = -(2.2e9 / phi) * (1 / m.bulk_modulus_Pa - 1 / m.grain_bulk_modulus_Pa) * dmean;
  const double tr2 = (dmean + m.biot_a * dP_lin) / m.bulk_modulus_Pa;
  const auto u = pf.solve(m0, phi * V, V, phi, tr2, 0.1e6);
  EXPECT_NEAR(u.dP / dP_lin, 1.0, 1e-3);
  EXPECT_NEAR(pf.d_mean(tr2, u.dP) / dmean, 1.0, 1e-3);
  EXPECT_GT(g, 0.7);  // the plane-strain gain of the base set (model.md 11.13: 0.74)
}

TEST(PoreFluidLaw, BiotRuleGivesTheBiotModulus) {
  // Undrained, rule "biot", plane strain: dP = -M a d theta, 1/M = phi/K_fl + (a - phi)/Ks
  // (verification.md sec. 4: M = 16.43 GPa). Tolerance 1e-3 (second-order EOS term).
  Material m;
  m.derive();
  const auto pf = base_law(m, true);
  const double M = 1 / (0.1 / 2.2e9 + (m.biot_a - 0.1) / m.grain_bulk_modulus_Pa);
  EXPECT_NEAR(M / 16.43e9, 1.0, 1e-3);
  const double theta = -1e-5;
  const auto u = pf.solve(100, 0.1, 1.0, 0.1, theta, 0.1e6);
  EXPECT_NEAR(u.dP / (-M * m.biot_a * theta), 1.0, 1e-3);
}

// A closed sample (every face impermeable) loaded for 1e5 steps keeps its fluid mass to 1e-12
// relative: mass moves only pairwise, so only rounding (~1e-16 per transfer) changes the sum.
TEST(Fluid, ClosedSampleConservesMass) {
  const Scene s = wet({"sample.width=0.004", "sample.element_size=0.0005", "solid.permeability=1e-14",
                       "fluid.boundary_left=impermeable", "fluid.boundary_right=impermeable",
                       "loading.strain_rate=1", "solid.fracture=false", "run.max_steps=100000"});
  Simulation sim(s);
  const double m0 = sim.total_fluid_mass();
  for (int k = 0; k < 100000; ++k) sim.step();
  EXPECT_EQ(sim.fluid_ledger().reservoir_inflow_kg, 0.0);
  EXPECT_LT(std::abs(sim.total_fluid_mass() - m0) / m0, 1e-12);
  // and the pressure did change: the test is not vacuous
  EXPECT_GT(sim.elements().pore_pressure[sim.centre_element()], 0.1e6 + 1e5);
}

// Rigid skeleton, slab of width W drained at x = 0, W, initial overpressure dp: the centre follows
// the series of verification.md sec. 3 within 1% of dp at D t/W^2 = 0.02, 0.10, 0.30. The
// drained faces pass through the long rows' end elements (held at P0) so the effective width is W.
TEST(Fluid, PressureDiffusionInRigidSkeleton) {
  const double k = 4.8e-15, eta = 1e-3, phi = 0.1, Kfl = 2.2e9, W = 0.01, dp = 1e6;
  const Scene s = wet({"sample.width=0.01", "sample.height=0.002", "sample.element_size=0.00025",
                       "fluid.skeleton=rigid", "solid.permeability=4.8e-15",
                       "fluid.initial_pressure=1.1e6", "fluid.boundary_pressure=0.1e6"});
  Simulation sim(s);
  const double D = k * Kfl / (eta * phi);
  // the centre: the element at x = W/2 in a long row near mid-height
  const auto& lat = sim.lattice();
  std::uint32_t c = 0;
  double best = 1e300;
  for (std::size_t i = 0; i < lat.size(); ++i) {
    const double dist = std::abs(lat.x[i] - W / 2) + std::abs(lat.row[i] - lat.rows / 2) * 1e-9;
    if (lat.row[i] % 2 == 1 && dist < best) {
      best = dist;
      c = std::uint32_t(i);
    }
  }
  ASSERT_LT(std::abs(lat.x[c] - W / 2), 1e-12);
  const double reference[3][2] = {{0.02, 0.97516}, {0.10, 0.47449}, {0.30, 0.06592}};
  for (const auto& [tau, expected] : reference) {
    while (sim.time() + 0.5 * sim.dt() < tau * W * W / D) sim.step();
    const double P = sim.elements().pore_pressure[c];
    EXPECT_NEAR((P - 0.1e6) / dp, expected, 0.01) << "D t/W^2 = " << tau;
    ::testing::Test::RecordProperty("centre_at_" + std::to_string(tau), std::to_string((P - 0.1e6) / dp));
  }
}

// Terzaghi consolidation (verification.md sec. 5), rule "biot": a plane-strain column on rollers
// (periodic in x), base fixed and impermeable, top drained and loaded by a step q. The base
// pressure follows the series within 2% of p0 at T_v = 0.07, 0.28, 0.70. The column is 41 rows;
// the drainage length is from the base's cell edge to the top's, and the series is evaluated at
// the bottom row's centre. The column is 21 rows; the step is a smooth ramp of about five periods
// of its fundamental mode (4 h / c_P = 6.3 us), whose ringing pair damping at 30% of critical
// removes (the undrained response settles to 0.1% within ~12 periods); consolidation
// (t(T_v = 0.07) = 0.6 ms) is 100 such periods, so the skeleton's lag is negligible. Time counts
// from the middle of the ramp. (Cundall local damping is not used: at 0.3 it stalled the column
// at 97% of the load, a static-friction-like lock.)
TEST(Fluid, TerzaghiConsolidation) {
  const double q = 1e6;
  const Scene s = wet({"scene.plane=strain", "sample.width=0.001", "sample.height=0.00455",
                       "sample.element_size=0.00025", "sample.periodic_x=true",
                       "fluid.pore_volume_rule=biot", "fluid.boundary_top=drained",
                       "solid.permeability=1.9e-16", "solid.fracture=false", "loading.mode=stress",
                       "loading.target_stress=1e6", "loading.ramp_time=3e-5", "run.max_time=1",
                       "numerics.damping_ratio=0.3"});
  Simulation sim(s);
  const Material& m = sim.materials()[0];
  const double K = m.bulk_modulus_Pa, G = m.shear_modulus_Pa, a = m.biot_a, phi = m.porosity;
  const double M = 1 / (phi / 2.2e9 + (a - phi) / m.grain_bulk_modulus_Pa);
  const double Kv = K + 4 * G / 3;
  const double cv = (1.9e-16 / 1e-3) * M * Kv / (Kv + a * a * M);
  const double p0 = a * M * q / (Kv + a * a * M);
  const auto& lat = sim.lattice();
  const double h = lat.rows * lat.row_spacing();
  const double z = 0.5 * lat.row_spacing();
  auto series = [&](double Tv) {
    double sum = 0;
    for (int k = 1; k < 400; ++k) {
      const double n = 2 * k - 1;
      sum += (k % 2 ? 1 : -1) / n * std::cos(n * std::numbers::pi * z / (2 * h)) *
             std::exp(-n * n * std::numbers::pi * std::numbers::pi * Tv / 4);
    }
    return 4 / std::numbers::pi * sum;
  };
  const double t0 = 0.5 * s.loading.ramp_time_s;
  for (const double Tv : {0.07, 0.28, 0.70}) {
    while (sim.time() - t0 < Tv * h * h / cv) sim.step();
    double P = 0;
    int n = 0;
    for (std::size_t i = 0; i < lat.size(); ++i)
      if (lat.row[i] == 0) {
        P += sim.elements().pore_pressure[i] - 0.1e6;
        ++n;
      }
    P /= n;
    EXPECT_NEAR(P / p0, series(Tv), 0.02) << "T_v = " << Tv;
    ::testing::Test::RecordProperty("base_at_" + std::to_string(Tv), std::to_string(P / p0));
  }
}

// Undrained (k = 0) strength with the "stress" rule is eq. 11 within 0.5% (verification.md sec. 4:
// 62.82 MPa for b = 0.1, 32.65 MPa for b = 1; measured -0.02% and -0.27%, the equation of state's
// nonlinearity, model.md 11.11; 0.5% of sigma_min is 4% of the Fig. 1a transition).
TEST(Fluid, UndrainedStrengthIsEq11) {
  for (const auto& [b, expected] : {std::pair{"0.1", 62.82e6}, std::pair{"1", 32.65e6}}) {
    const double st = strength(wet({"solid.permeability=0", std::string("solid.pore_pressure_factor=") + b}));
    std::printf("undrained b = %s: %.5f of eq. 11\n", b, st / expected);
    EXPECT_NEAR(st / expected, 1.0, 0.005) << "b = " << b << ": " << st;
  }
}

// The feedback-gain guard uses the gain of the scene's own closure (model.md 11.13). phi0 = 0.05 in
// plane stress has g = K_fl a^2 beta/(phi0 K) = 0.56 (the plane-strain gain 1.49 used to refuse it);
// it now runs, and stays stable through filtration in the transition (A_fluid = 1.25e7 Pa, explicit
// sub-steps sized by (1 - g)) and undrained: status "ok", the pressure equation always has its root,
// the strength between eq. 11 and the dry 70 MPa (measured: 60.21 MPa against eq. 11's 56.97 MPa),
// and the undrained one within 0.5% of eq. 11 (measured 56.81 MPa, -0.27%).
TEST(Fluid, PlaneStressGainBelowTheGuardRunsStable) {
  for (const char* k : {"2.5e-15", "0"}) {
    const Scene s = wet({"solid.porosity=0.05", std::string("solid.permeability=") + k});
    ASSERT_NEAR(s.fluid->feedback_gain, 0.56, 0.01);
    const RunResult r = run_scene(s);
    ASSERT_EQ(r.status, "ok") << r.message;
    const double st = r.outcomes["strength_Pa"].get<double>();
    const double eq11 = r.outcomes["sigma_min_eq11_Pa"].get<double>();
    std::printf("phi0 = 0.05, k = %s: strength %.4f MPa, eq. 11 %.4f MPa, no-root element-steps %g\n", k,
                st / 1e6, eq11 / 1e6, r.outcomes["pressure_no_root_element_steps"].get<double>());
    EXPECT_EQ(r.outcomes["pressure_no_root_element_steps"].get<double>(), 0.0);
    EXPECT_LT(st, 70.5e6);
    if (std::string(k) == "0") {
      EXPECT_NEAR(st / eq11, 1.0, 0.005);
    } else {
      EXPECT_GT(st, eq11);
    }
  }
}

// Rule "biot", undrained: the pore pressure follows Skempton's B = aM/K_u = 0.549 against the
// centre element's mean stress change, within 2%.
TEST(Fluid, BiotRuleUndrainedMatchesSkemptonB) {
  const Scene s = wet({"solid.permeability=0", "fluid.pore_volume_rule=biot", "scene.plane=strain",
                       "solid.fracture=false"});
  Simulation sim(s);
  test::load_to(sim, 2e-3);
  const auto& e = sim.elements();
  const auto c = sim.centre_element();
  const double mean = (e.sxx[c] + e.syy[c] + e.szz[c]) / 3;
  const double B = -(e.pore_pressure[c] - 0.1e6) / mean;
  EXPECT_NEAR(B / 0.549, 1.0, 0.02) << B;
}

// Drained limit: large k and slow loading (A_fluid = 6e4 Pa) gives the dry strength within 1%, and
// the fluid module with a = 0 (Ks = K) and b = 0 reproduces the dry run (to 1e-9: the same
// arithmetic on the solid).
TEST(Fluid, DrainedLimitAndNoCouplingGiveTheDryRun) {
  const double dry = strength(test::scene_of({"sample.width=0.01", "sample.element_size=0.0005",
                                              "loading.strain_rate=25"}));
  const double drained = strength(wet({"solid.permeability=1e-12"}));
  EXPECT_NEAR(drained / dry, 1.0, 0.01);
  const double uncoupled = strength(wet({"solid.grain_bulk_modulus=12.5e9",
                                         "solid.pore_pressure_factor=0"}));
  EXPECT_NEAR(uncoupled / dry, 1.0, 1e-9);
}

// Explicit and implicit filtration give the same strength within 0.5% at a mid-range
// A_fluid = 6e6 Pa.
TEST(Fluid, ExplicitAndImplicitFiltrationAgree) {
  const double ex = strength(wet({"solid.permeability=1e-14", "fluid.filtration=explicit"}));
  const double im = strength(wet({"solid.permeability=1e-14", "fluid.filtration=implicit"}));
  EXPECT_NEAR(im / ex, 1.0, 0.005) << ex << " vs " << im;
}

// The same comparison where the explicit scheme takes many sub-steps per step (a small sub-step
// safety factor: the sub-steps' own error is what is tested), at A = 6.25e6 Pa in the transition;
// the first failure, which depends on the pressure field alone, is compared too.
TEST(Fluid, ExplicitWithManySubstepsAgreesWithImplicit) {
  const auto ex = run_scene(wet({"solid.permeability=1e-14", "fluid.filtration=explicit",
                                 "fluid.substep_safety=0.005"}));
  const auto im = run_scene(wet({"solid.permeability=1e-14", "fluid.filtration=implicit"}));
  ASSERT_EQ(ex.status, "ok");
  ASSERT_EQ(im.status, "ok");
  const auto n = ex.outcomes["filtration_max_substeps"].get<std::int64_t>();
  EXPECT_GE(n, 20) << "explicit sub-steps per step";
  auto ratio = [&](const char* key) {
    return im.outcomes[key].get<double>() / ex.outcomes[key].get<double>();
  };
  std::printf("explicit x%lld vs implicit: strength %.5f, first failure %.5f\n", (long long)n,
              ratio("strength_Pa"), ratio("first_failure_stress_Pa"));
  // measured (34 sub-steps): 2e-5 and 1e-5 apart; tolerance 0.1%
  EXPECT_NEAR(ratio("strength_Pa"), 1.0, 0.001);
  EXPECT_NEAR(ratio("first_failure_stress_Pa"), 1.0, 0.001);
}

// Zero-strain Biot patch (model.md 3.2): a pressure change dP at fixed strain (fluid added to
// every element, no motion) gives the Biot stress sigma_ab = -a dP delta_ab in every interior
// element (plane strain: sigma_zz too), through the element stage, the pair law and the Love sum.
TEST(Fluid, ZeroStrainBiotPatch) {
  const Scene s = wet({"scene.plane=strain", "sample.width=0.004", "sample.height=0.004",
                       "sample.element_size=0.0005", "sample.periodic_x=true",
                       "solid.permeability=0", "fluid.pore_volume_rule=biot"});
  Simulation sim(s);
  auto& e = sim.elements();
  for (auto& m : e.fluid_mass) m *= 1 + 1e-4;
  sim.pair_increments();  // zero velocities: zero strain
  sim.element_strain();
  sim.pair_stress();
  sim.love_stress();
  const double a = sim.materials()[0].biot_a;
  const auto& L = sim.lattice();
  int checked = 0;
  for (std::size_t i = 0; i < e.size(); ++i) {
    if (L.row[i] == 0 || L.row[i] == L.rows - 1) continue;  // free faces: partial Love sums
    const double dP = e.pore_pressure[i] - 0.1e6;
    ASSERT_GT(dP, 1e4);
    EXPECT_NEAR(e.sxx[i] / (-a * dP), 1.0, 1e-9) << i;
    EXPECT_NEAR(e.syy[i] / (-a * dP), 1.0, 1e-9) << i;
    EXPECT_NEAR(e.szz[i] / (-a * dP), 1.0, 1e-9) << i;
    EXPECT_NEAR(e.sxy[i] / (a * dP), 0.0, 1e-9) << i;
    ++checked;
  }
  EXPECT_GT(checked, 20);
}
