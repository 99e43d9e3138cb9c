// What broken pairs carry (solid.post_failure), and the pore volume of a plastic return.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/laws/coulomb_contact.hpp"
#include "engine/run.hpp"
#include "tests/engine/scene_helpers.hpp"

using namespace hca;

// --- the broken-pair law at hand-computed points (mu = 0.5, a P_gauge = 4 MPa) ---

TEST(PostFailure, EffectiveJudgesOnTheEffectiveStress) {
  const law::CoulombContact c{0.5};
  double s = -10e6, t = 5e6;  // effective -6 MPa: in contact, |tau| <= 3 MPa
  EXPECT_TRUE(c.apply(law::PostFailure::effective, s, t, 4e6));
  EXPECT_DOUBLE_EQ(s, -10e6);
  EXPECT_DOUBLE_EQ(t, 3e6);
  s = -3e6, t = -1e6;  // effective +1 MPa: open, carries nothing
  EXPECT_FALSE(c.apply(law::PostFailure::effective, s, t, 4e6));
  EXPECT_EQ(s, 0.0);
  EXPECT_EQ(t, 0.0);
}

TEST(PostFailure, TotalJudgesOnTheTotalStress) {
  const law::CoulombContact c{0.5};
  double s = -10e6, t = 6e6;  // total -10 MPa: |tau| <= 5 MPa whatever the pressure
  EXPECT_TRUE(c.apply(law::PostFailure::total, s, t, 4e6));
  EXPECT_DOUBLE_EQ(s, -10e6);
  EXPECT_DOUBLE_EQ(t, 5e6);
  s = -3e6, t = -1e6;  // total compression: still in contact although the effective is tensile
  EXPECT_TRUE(c.apply(law::PostFailure::total, s, t, 4e6));
  EXPECT_DOUBLE_EQ(s, -3e6);
  EXPECT_DOUBLE_EQ(t, -1e6);
  s = 2e6, t = 1e6;
  EXPECT_FALSE(c.apply(law::PostFailure::total, s, t, 4e6));
  EXPECT_EQ(s, 0.0);
}

TEST(PostFailure, NoneCarriesNothing) {
  const law::CoulombContact c{0.5};
  double s = -10e6, t = 1e6;
  EXPECT_FALSE(c.apply(law::PostFailure::none, s, t, 0.0));
  EXPECT_EQ(s, 0.0);
  EXPECT_EQ(t, 0.0);
}

TEST(PostFailure, MixedPairsFollowTheWeakerRule) {
  using law::PostFailure;
  EXPECT_EQ(law::weaker(PostFailure::total, PostFailure::total), PostFailure::total);
  EXPECT_EQ(law::weaker(PostFailure::total, PostFailure::effective), PostFailure::effective);
  EXPECT_EQ(law::weaker(PostFailure::effective, PostFailure::none), PostFailure::none);
}

// --- the whole sample (b = 1, A = 6e6 Pa, where the peak and the first failure differ most:
// model.md 11b item 14): nothing before the first break depends on the rule (bitwise); with
// "none" the first break starts the collapse (peak = first failure to 0.1%), and both rules that
// carry something peak higher. (Which of "effective" and "total" peaks higher is not a law: at
// W/d = 10 "effective" gave 48.4 and "total" 42.6 MPa; docs/model.md has the quick Fig. 1 values.)
// ---
TEST(PostFailure, FirstFailureIsTheSameAndNoneCollapsesAtIt) {
  double first[3], peak[3];
  const char* rules[3] = {"none", "effective", "total"};
  for (int r = 0; r < 3; ++r) {
    const Scene s = test::scene_of({"sample.element_size=0.001", "solid.permeability=1e-15",
                                    "solid.pore_pressure_factor=1", "fluid.viscosity=1e-3",
                                    "loading.strain_rate=25",
                                    std::string("solid.post_failure=") + rules[r]});
    const auto res = run_scene(s);
    ASSERT_EQ(res.status, "ok") << rules[r] << ": " << res.message;
    first[r] = res.outcomes["first_failure_stress_Pa"].get<double>();
    peak[r] = res.outcomes["strength_Pa"].get<double>();
    std::printf("post_failure = %-9s first failure %.4f MPa, peak %.4f MPa\n", rules[r],
                first[r] / 1e6, peak[r] / 1e6);
  }
  EXPECT_EQ(first[0], first[1]);  // bitwise: the rule acts only on broken pairs
  EXPECT_EQ(first[1], first[2]);
  EXPECT_LE(peak[0], first[0] * (1 + 1e-3));
  EXPECT_GT(peak[1], 1.1 * peak[0]);
  EXPECT_GT(peak[2], 1.1 * peak[0]);
}

// --- pore volume of a plastic return at zero total strain (plane strain, k = 0) ---
// Every element of a small sample is set just above yield (f = 100 Pa, so the pressure change is
// linear to 1e-8) and returned: its pore volume grows by (1 - a) d theta_p V, the dilatancy less
// the grains' share (both rules), within 1e-6 relative; the undrained element stage that follows
// lowers the pressure by the linear undrained response to that change:
//   biot:   dP = -M (1 - a) d theta_p,                 1/M = phi/K_fl + (a - phi)/Ks
//   stress: dP = -(1 - a) d theta_p / (phi/K_fl - a^2/K)
void dilation_at_zero_strain(const std::string& rule) {
  const Scene scene = test::scene_of({"scene.plane=strain", "sample.width=0.002",
                                      "sample.height=0.003", "sample.element_size=0.0005",
                                      "sample.periodic_x=true", "solid.plasticity=true",
                                      "solid.permeability=0", "fluid.viscosity=1e-3",
                                      "fluid.pore_volume_rule=" + rule});
  Simulation sim(scene);
  const Material& m = sim.materials()[0];
  auto& e = sim.elements();
  const double mean = -30e6, f_over = 100;
  const double tau = m.yield_stress_Pa - m.internal_friction * mean + f_over;
  std::vector<double> v0(e.size());
  for (std::size_t i = 0; i < e.size(); ++i) {
    e.sxx[i] = e.syy[i] = e.szz[i] = mean;
    e.sxy[i] = tau;  // sqrt(J2) = tau
    v0[i] = e.pore_volume[i];
  }
  sim.plasticity();
  const double a = m.biot_a, phi = m.porosity, Kfl = 2.2e9, K = m.bulk_modulus_Pa;
  const double M = 1 / (phi / Kfl + (a - phi) / m.grain_bulk_modulus_Pa);
  for (std::size_t i = 0; i < e.size(); ++i) {
    const double dtp = e.theta_p[i];
    ASSERT_GT(dtp, 0);
    EXPECT_NEAR((e.pore_volume[i] - v0[i]) / ((1 - a) * dtp * e.volume[i]), 1.0, 1e-6) << i;
  }
  sim.pair_increments();  // zero velocities: zero strain increment
  sim.element_strain();
  for (std::size_t i = 0; i < e.size(); ++i) {
    const double dtp = e.theta_p[i];
    const double expected = rule == "biot" ? -M * (1 - a) * dtp
                                           : -(1 - a) * dtp / (phi / Kfl - a * a / K);
    EXPECT_NEAR((e.pore_pressure[i] - 0.1e6) / expected, 1.0, 1e-6) << i;
  }
}

TEST(PlasticPores, DilationAtZeroStrainBiotRule) { dilation_at_zero_strain("biot"); }
TEST(PlasticPores, DilationAtZeroStrainStressRule) { dilation_at_zero_strain("stress"); }
