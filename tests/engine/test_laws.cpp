// Each law at hand-computed points.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/laws/coulomb_contact.hpp"
#include "engine/laws/drucker_prager.hpp"
#include "engine/laws/nikolaevskiy.hpp"
#include "engine/laws/pair_elastic.hpp"
#include "engine/laws/plane_closure.hpp"
#include "engine/material.hpp"
#include "hca/laws_common/c_solid.hpp"

using namespace hca;

TEST(Material, DerivesBaseSandstone) {
  Material m;  // E = 15 GPa, K = 12.5 GPa, Ks = 35.7 GPa (parameters.md)
  m.derive();
  EXPECT_NEAR(m.shear_modulus_Pa, 5.769230769e9, 1e3);  // 3KE/(9K - E)
  EXPECT_NEAR(m.poisson_ratio, 0.3, 1e-12);
  EXPECT_NEAR(m.biot_a, 1 - 12.5 / 35.7, 1e-12);
  EXPECT_NEAR(m.many_body_c, 1 - 2 * m.shear_modulus_Pa / (3 * 12.5e9), 1e-12);
  // K_ps = 2GK/(lambda_L + 2G); plane-stress E = 9 K_ps G/(3 K_ps + G)... check via nu:
  // for uniaxial plane stress, d sigma_mean = -sigma/3 and tr2 = eps_yy (1 - nu) = -sigma(1-nu)/E
  EXPECT_NEAR(m.k_plane_stress_Pa * (1 - m.poisson_ratio) / m.young_modulus_Pa, 1.0 / 3, 1e-12);
  EXPECT_NEAR(m.beta_plane_stress, 0.381, 1e-3);  // model.md 11.10
}

TEST(PairElastic, EqualMaterialsSplitEvenly) {
  const auto law = law::PairElastic::between(5e9, 5e9);
  EXPECT_DOUBLE_EQ(law.k_Pa, 10e9);  // 2G
  EXPECT_DOUBLE_EQ(law.w_i, 0.5);
  EXPECT_DOUBLE_EQ(law.d_sigma(1e-4, 0.6 * 2e6, 0.6 * 4e6), 10e9 * 1e-4 + 0.3 * 6e6);
  EXPECT_DOUBLE_EQ(law.d_tau(2e-4), 2e6);
}

TEST(PairElastic, StressAfterTheStepIsTheStartPlusTheIncrement) {
  // the form the pair loop calls: sigma0 + k dr/r + w_i D_i + w_j D_j, tau0 + k dl/r
  const auto law = law::PairElastic::between(5e9, 5e9);  // k = 10 GPa, w = 1/2
  EXPECT_NEAR(law.sigma_after(-3e6, 1e-4, 2e6, 4e6), -3e6 + 1e6 + 1e6 + 2e6, 1e-6);
  EXPECT_NEAR(law.tau_after(1e6, -2e-4), 1e6 - 2e6, 1e-6);
  const auto un = law::PairElastic::between(4e9, 8e9);  // k = 2 (8)(16)/24 = 32/3 GPa, w_i = 2/3
  EXPECT_NEAR(un.sigma_after(0, 3e-4, 3e6, -6e6), 32.0e9 / 3 * 3e-4 + 2e6 - 2e6, 1e-6);
}

TEST(PairElastic, UnequalMaterialsKeepNewtonThree) {
  // Solve the 2x2 split by hand: q(de_i + de_j) = dr with q = r/2, 2G_i de_i + c_i m_i = 2G_j de_j
  // + c_j m_j; both sides must give the returned d sigma.
  const double Gi = 4e9, Gj = 8e9, ci = 0.5, cj = 0.7, mi = 1e6, mj = -3e6, s = 2e-4;  // s=dr/r
  const auto law = law::PairElastic::between(Gi, Gj);
  const double ds = law.d_sigma(s, ci * mi, cj * mj);
  const double de_i = (ds - ci * mi) / (2 * Gi), de_j = (ds - cj * mj) / (2 * Gj);
  EXPECT_NEAR(de_i + de_j, 2 * s, 1e-15);
}

TEST(DruckerPrager, UniaxialChecks) {
  const law::DruckerPrager dp{3.0};
  auto uni = [&](double syy) {
    const auto inv = law::StressInvariants::of(0, syy, 0, 0);
    return dp.equivalent(inv.mean_Pa, inv.eq_Pa);
  };
  EXPECT_NEAR(uni(-70e6), 70e6, 1e-6);         // compression: sigma_DP = sigma
  EXPECT_NEAR(uni(70e6 / 3), 70e6, 1e-6);      // tension: lambda sigma_t = sigma_c
  // pore pressure P raises sigma_DP by 1.5 (lambda - 1) b P
  EXPECT_NEAR(dp.equivalent(0, 0, 1e6), 3e6, 1e-9);
}

TEST(StressInvariants, PureShear) {
  const auto inv = law::StressInvariants::of(0, 0, 0, 10e6);
  EXPECT_NEAR(inv.mean_Pa, 0, 1e-9);
  EXPECT_NEAR(inv.eq_Pa, std::sqrt(3.0) * 10e6, 1e-6);
}

TEST(Nikolaevskiy, PlaneStrainReturnLandsOnSurface) {
  const law::Nikolaevskiy rule{5e9, 12e9, 0.3, 0.4, 20e6};
  // trial: mean -10 MPa, tau 40 MPa: f = 0.3(-10) + 40 - 20 = 17 MPa
  const auto r = rule.plane_strain(-10e6, 40e6, 0);
  ASSERT_TRUE(r.yielded);
  const double dg = 17e6 / (5e9 + 0.3 * 0.4 * 12e9);
  EXPECT_NEAR(r.d_gamma_p, dg, 1e-18);
  EXPECT_NEAR(r.mean_fin_Pa, -10e6 - 0.4 * 12e9 * dg, 1e-6);   // dilation under constraint
  EXPECT_NEAR(r.M, (40e6 - 5e9 * dg) / 40e6, 1e-15);
  EXPECT_NEAR(r.d_theta_p, 0.4 * dg, 1e-18);
  EXPECT_NEAR(rule.yield(r.mean_fin_Pa, r.M * 40e6, 0), 0, 1e-6);  // f = 0 after the return
  EXPECT_FALSE(rule.plane_strain(-10e6, 22e6, 0).yielded);         // f = -1 MPa: elastic
}

TEST(Nikolaevskiy, HardeningRaisesTheYieldStressAndSlowsTheFlow) {
  // h = 2 GPa, gamma_p = 1e-3 already: Y = 20 + 2 = 22 MPa; trial mean -10, tau 40 MPa:
  // f = 0.3(-10) + 40 - 22 = 15 MPa, d gamma_p = 15 MPa / (G + beta Lambda K + h)
  const law::Nikolaevskiy rule{5e9, 12e9, 0.3, 0.4, 20e6, 2e9};
  EXPECT_NEAR(rule.yield_stress(1e-3), 22e6, 1e-6);
  const auto r = rule.plane_strain(-10e6, 40e6, 0, 1e-3);
  ASSERT_TRUE(r.yielded);
  const double dg = 15e6 / (5e9 + 0.3 * 0.4 * 12e9 + 2e9);
  EXPECT_NEAR(r.d_gamma_p, dg, 1e-18);
  // consistency: on the hardened surface after the return
  EXPECT_NEAR(rule.yield(r.mean_fin_Pa, r.M * 40e6, 0, 1e-3 + dg), 0, 1e-6);
}

TEST(Nikolaevskiy, PlaneStressScalesToSurface) {
  const law::Nikolaevskiy rule{5e9, 12e9, 0.0, 0.0, 20e6};
  const auto r = rule.plane_stress(-20e6, 60e6 / std::sqrt(3.0), 0);
  ASSERT_TRUE(r.yielded);
  EXPECT_NEAR(r.M * 60e6, std::sqrt(3.0) * 20e6, 1e-6);  // uniaxial: sigma = sqrt(3) Y
}

// The closures take plain numbers (ElementLaws builds them from the material's fields).
TEST(PlaneClosure, PlaneStrainMeanAndOutOfPlaneIncrement) {
  const law::PlaneStrainClosure cl{12.5e9, 0.8};
  EXPECT_DOUBLE_EQ(cl.d_mean(-1e-4), -1.25e6);  // K tr2 = 12.5 GPa x (-1e-4)
  EXPECT_DOUBLE_EQ(cl.d_zz(-1.25e6), -1e6);     // c d sigma_mean = 0.8 x (-1.25 MPa)
}

TEST(PlaneClosure, PlaneStressMeanIncrement) {
  const law::PlaneStressClosure cl{8e9};
  EXPECT_DOUBLE_EQ(cl.d_mean(2.5e-4), 2e6);  // K_ps tr2 = 8 GPa x 2.5e-4
}

// eq. 12 with K_seed = 3 K_b (laws-common/hca/laws_common/c_solid.hpp), at E = 15 GPa, a = 0.65,
// phi0 = 1/8 (phi0^(2/3) = 1/4), K_b = 12.5 GPa (K_seed = 37.5 GPa), b = 1, sigma_c = 100 MPa:
//   main:        15e9 x 0.65 x 1/4 / 37.5e9 x 1 / 1e4               = 0.065 / 1e4 = 6.5e-6 Pa^-1/2
//   alternative: 15e9^2 x 0.65 / (1/8 x 37.5e9^3) x 1 x 1e4         = (1664/75) 1e-8 Pa^-1/2
TEST(CSolid, BothReadingsWithTheSeedModulus) {
  EXPECT_DOUBLE_EQ(law::CSolid::seed_bulk_modulus(12.5e9), 37.5e9);
  EXPECT_NEAR(law::CSolid::main(15e9, 0.65, 0.125, 12.5e9, 1.0, 100e6), 6.5e-6, 1e-12 * 6.5e-6);
  EXPECT_NEAR(law::CSolid::alternative(15e9, 0.65, 0.125, 12.5e9, 1.0, 100e6), 1664.0 / 75 * 1e-8,
              1e-12 * 2.2e-7);
  // b scales both; sigma_c enters as 1/sqrt (main) and sqrt (alternative)
  EXPECT_NEAR(law::CSolid::main(15e9, 0.65, 0.125, 12.5e9, 0.5, 400e6), 6.5e-6 / 4, 1e-12 * 6.5e-6);
  EXPECT_NEAR(law::CSolid::alternative(15e9, 0.65, 0.125, 12.5e9, 0.5, 400e6), 1664.0 / 75 * 1e-8,
              1e-12 * 2.2e-7);
}

TEST(CoulombContact, CompressionOnlyWithFriction) {
  const law::CoulombContact c{0.5};
  double s = 1e6, t = 1e6;
  c.limit(s, t);
  EXPECT_EQ(s, 0);
  EXPECT_EQ(t, 0);
  s = -2e6;
  t = -3e6;
  c.limit(s, t);
  EXPECT_EQ(s, -2e6);
  EXPECT_EQ(t, -1e6);
}
