// Mandel's problem: the closed form of mandel.hpp against facts it was not built from: the
// undrained start (series -> 1), the drained end (-> 0), the Mandel-Cryer overshoot, the
// early-time asymptote, the uncoupled limit (Terzaghi's published T50, T90), the two published
// forms of the consolidation coefficient and of p0, and a 1D finite-difference integration of the
// coupled problem built from the moduli alone.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "tests/engine/mandel.hpp"

using namespace hca::test;

namespace {

const double kPi = std::acos(-1.0);

// Engine inputs (E, K, Ks, phi0, K_fl) -> Mandel inputs; k/eta = 1e-15/1e-3, a = 5 mm.
MandelInputs material(double E, double K, double Ks, double phi0, double K_fl) {
  const double a = 1 - K / Ks;
  return {K, shear_modulus(E, K), a, biot_modulus(phi0, K_fl, a, Ks), 1e-15 / 1e-3, 5e-3};
}
MandelInputs base() { return material(15e9, 12.5e9, 35.7e9, 0.1, 2.2e9); }  // nu = 0.3: 2.09%
// Candidates for the engine's Mandel test (overshoot >= 5%), E = 15 GPa, phi0 = 0.1, K_fl = 2.2 GPa:
MandelInputs cand_a() { return material(15e9, 6.25e9, 35.7e9, 0.1, 2.2e9); }  // nu = 0.1: 6.31%
MandelInputs cand_b() { return material(15e9, 6.25e9, 100e9, 0.1, 2.2e9); }   // nu = 0.1: 7.84%
MandelInputs cand_c() { return material(15e9, 5.0e9, 100e9, 0.1, 2.2e9); }    // nu = 0:   9.64%
MandelInputs candidate() { return cand_b(); }

// The moduli route (no Poisson ratios, no B): L = K + 4G/3, lambda = K - 2G/3, S = 1/M + a^2/L.
// With sigma_xx = 0 and eps_yy uniform (rigid platens), the problem reduces to
//   p_T + eta pbar_T = p_xixi,  eta = 2 G a^2 / (L (L + lambda) S),  p(+-1) = 0,
// pbar the mean of p over the width, starting from the uniform undrained p0, where
//   p0 / sigma = a / ((L + lambda) S + 2 G a^2 / L).
struct Moduli {
  double L, lam, S, eta, p0_per_stress;
};
Moduli moduli(const MandelInputs& in) {
  Moduli m;
  const double K = in.K_Pa, G = in.G_Pa, a = in.biot_a;
  m.L = K + 4 * G / 3;
  m.lam = K - 2 * G / 3;
  m.S = 1 / in.biot_modulus_Pa + a * a / m.L;
  m.eta = 2 * G * a * a / (m.L * (m.L + m.lam) * m.S);
  m.p0_per_stress = a / ((m.L + m.lam) * m.S + 2 * G * a * a / m.L);
  return m;
}

// Backward Euler on the half width [0, 1] (symmetry at 0, p = 0 at 1) by finite volumes: N cells
// centred at (i + 1/2)/N (the mean is their plain average, so the undrained start holds exactly
// mean 1), on the graded times T_k = T_end (k/K)^3; returns p/p0 of the centre cell (x = h/2,
// O(h^2) from x = 0) for k = 0..K. The nonlocal term makes each step tridiagonal + rank one,
// solved by Sherman-Morrison.
std::vector<double> fd_centre(double eta, int N, int K, double T_end) {
  const double h = 1.0 / N;
  const std::size_t n = static_cast<std::size_t>(N);
  std::vector<double> p(n, 1.0);
  auto mean = [&](const std::vector<double>& v) {
    double s = 0;
    for (const double x : v) s += x;
    return s / static_cast<double>(v.size());
  };
  // (I - dt D) y = r, D: no flux at 0, flux -p_{N-1}/(h/2) out at 1 (Thomas).
  std::vector<double> cp(n), dp(n);
  auto solve = [&](double dt, const std::vector<double>& r, std::vector<double>& y) {
    const double s = dt / (h * h);
    for (std::size_t i = 0; i < n; ++i) {
      const double lower = i == 0 ? 0 : -s, upper = i + 1 == n ? 0 : -s;
      const double diag = 1 + (i == 0 ? s : 2 * s) + (i + 1 == n ? s : 0);
      const double den = diag - (i == 0 ? 0 : lower * cp[i - 1]);
      cp[i] = upper / den;
      dp[i] = (r[i] - (i == 0 ? 0 : lower * dp[i - 1])) / den;
    }
    y[n - 1] = dp[n - 1];
    for (std::size_t i = n - 1; i-- > 0;) y[i] = dp[i] - cp[i] * y[i + 1];
  };
  std::vector<double> out{1.0}, r(n), y(n), z(n), u(n, eta);
  double T = 0;
  for (int k = 1; k <= K; ++k) {
    const double Tn = T_end * std::pow(static_cast<double>(k) / K, 3), dt = Tn - T;
    // (p' - p) + eta (pbar' - pbar) = dt D p'  <=>  (I - dt D) p' + eta 1 pbar(p') = p + eta pbar
    const double pbar = mean(p);
    for (std::size_t i = 0; i < n; ++i) r[i] = p[i] + eta * pbar;
    solve(dt, r, y);
    solve(dt, u, z);
    const double f = mean(y) / (1 + mean(z));
    for (std::size_t i = 0; i < n; ++i) p[i] = y[i] - z[i] * f;
    out.push_back(p[0]);
    T = Tn;
  }
  return out;
}

}  // namespace

TEST(MandelClosedForm, BiotModulusOfTheEngineRule) {
  // 1/M = phi0/K_fl + (a - phi0)/Ks; base: a = 0.65.
  const double a = 1 - 12.5 / 35.7;
  EXPECT_NEAR(biot_modulus(0.1, 2.2e9, a, 35.7e9), 1 / (0.1 / 2.2e9 + (a - 0.1) / 35.7e9), 1e-3);
  EXPECT_NEAR(biot_modulus(0.1, 2.2e9, a, 35.7e9) / 1e9, 16.4320, 1e-3);
  EXPECT_THROW(biot_modulus(0.0, 2.2e9, a, 35.7e9), std::invalid_argument);
}

TEST(MandelClosedForm, DerivedConstantsAgreeWithTheModuliRoute) {
  for (const MandelInputs& in : {base(), candidate()}) {
    const MandelConstants m = mandel_constants(in);
    const Moduli q = moduli(in);
    const double E = 9 * in.K_Pa * in.G_Pa / (3 * in.K_Pa + in.G_Pa);
    EXPECT_NEAR(m.nu, E / (2 * in.G_Pa) - 1, 1e-12);
    // c: the Detournay-Cheng form in B and the Poisson ratios vs kappa/S.
    const double c_dc = 2 * in.mobility_m2_Pa_s * m.B * m.B * in.G_Pa * (1 - m.nu) *
                        (1 + m.nu_u) * (1 + m.nu_u) / (9 * (1 - m.nu_u) * (m.nu_u - m.nu));
    EXPECT_NEAR(m.c_m2_s / c_dc, 1, 1e-12);
    EXPECT_NEAR(m.c_m2_s * q.S / in.mobility_m2_Pa_s, 1, 1e-12);
    // p0 = sigma B (1 + nu_u)/3 vs the undrained plane-strain solve from the moduli.
    EXPECT_NEAR(m.p0_per_stress / q.p0_per_stress, 1, 1e-12);
    // The root equation's slope (1 - nu)/(nu_u - nu) is 1 + 1/eta of the reduced problem.
    EXPECT_NEAR((1 - m.nu) / (m.nu_u - m.nu), 1 + 1 / q.eta, 1e-9);
  }
  // base: nu = 0.3, B = 0.549, nu_u = 0.365
  const MandelConstants b = mandel_constants(base());
  EXPECT_NEAR(b.nu, 0.3, 1e-12);
  EXPECT_NEAR(b.B, 0.54932, 1e-5);
  EXPECT_NEAR(b.nu_u, 0.36497, 1e-5);
}

TEST(MandelClosedForm, RootsSolveTheirEquationOnePerBranch) {
  const MandelConstants m = mandel_constants(base(), 500);
  const double C = (1 - m.nu) / (m.nu_u - m.nu);
  for (std::size_t i = 0; i < m.alpha.size(); ++i) {
    const double al = m.alpha[i], n = static_cast<double>(i);
    EXPECT_GT(al, n * kPi);
    EXPECT_LT(al, (n + 0.5) * kPi);
    EXPECT_NEAR(std::sin(al) - C * al * std::cos(al), 0, 1e-12 * C * al);
  }
  // uncoupled limit: the roots of cos
  const auto r = mandel_roots(0.2, 0.2, 3);
  EXPECT_DOUBLE_EQ(r[2], 2.5 * kPi);
}

TEST(MandelClosedForm, UndrainedStartIsOne) {
  // The series at T = 0 is 1 for |x| < a (conditionally convergent: error ~ 1/N).
  const MandelConstants m = mandel_constants(base(), 20000);
  for (double xi : {0.0, 0.3, 0.7}) EXPECT_NEAR(mandel_series_ratio(m.alpha, xi, 0.0), 1, 1e-4);
  EXPECT_DOUBLE_EQ(mandel_centre_pressure_ratio(base(), 0.0), 1.0);
  // 200 terms are within 1e-4 of the converged series from T = 1e-5 on.
  const MandelConstants m200 = mandel_constants(base(), 200);
  for (double T : {1e-5, 3e-5, 1e-4, 1e-3})
    EXPECT_NEAR(mandel_series_ratio(m200.alpha, 0, T), mandel_series_ratio(m.alpha, 0, T), 1e-4);
  // At c t/a^2 = 1e-4 the centre is still within 0.3% of p0 (base) ...
  EXPECT_NEAR(mandel_series_ratio(m200.alpha, 0, 1e-4), 1, 3e-3);
  // ... and rises like the early-time asymptote p/p0 - 1 = 2 ((nu_u-nu)/(1-nu)) sqrt(T/pi)
  // (the drained rims, deficit 2 p0 sqrt(T/pi)/(1 + eta), shed load onto the core).
  for (const MandelInputs& in : {base(), candidate()}) {
    const MandelConstants mm = mandel_constants(in, 20000);
    const double T = 1e-6, slope = (mm.nu_u - mm.nu) / (1 - mm.nu);
    EXPECT_NEAR((mandel_series_ratio(mm.alpha, 0, T) - 1) / (2 * slope * std::sqrt(T / kPi)), 1,
                0.02);
  }
}

TEST(MandelClosedForm, DrainedEndIsZero) {
  const MandelInputs in = base();
  const MandelConstants m = mandel_constants(in);
  EXPECT_LT(std::fabs(mandel_centre_pressure_ratio(in, 5 * m.time_scale_s)), 1e-4);
  EXPECT_LT(std::fabs(mandel_centre_pressure_ratio(in, 20 * m.time_scale_s)), 1e-12);
  EXPECT_NEAR(mandel_pressure_ratio(in, in.half_width_m, 0.01 * m.time_scale_s), 0, 1e-12);
}

TEST(MandelClosedForm, MandelCryerOvershoot) {
  const MandelConstants b = mandel_constants(base());
  const MandelCentreHistory hb = mandel_centre_history(b);
  EXPECT_GT(hb.ratio_peak, 1.015);
  EXPECT_LT(hb.ratio_peak, 1.03);
  // the peak is a maximum of the sampled history, reached once
  for (double T = 1e-4; T < 2; T *= 1.05)
    EXPECT_LE(mandel_series_ratio(b.alpha, 0, T), hb.ratio_peak + 1e-12);
  // The engine-test candidates: overshoot >= 5%, and their history (T = c t / a^2), which the
  // finite-difference test below reproduces independently.
  struct Expect {
    MandelInputs in;
    double peak, T_peak, T_one, T_half;
  };
  for (const Expect& e : {Expect{base(), 1.020894, 0.04606, 0.08529, 0.4173},
                          Expect{cand_a(), 1.063115, 0.06037, 0.13195, 0.4996},
                          Expect{cand_b(), 1.078429, 0.06449, 0.14778, 0.5331},
                          Expect{cand_c(), 1.096353, 0.06905, 0.16673, 0.5757}}) {
    const MandelCentreHistory h = mandel_centre_history(mandel_constants(e.in));
    EXPECT_NEAR(h.ratio_peak, e.peak, 2e-6);
    EXPECT_NEAR(h.T_peak, e.T_peak, 1e-4);
    EXPECT_NEAR(h.T_back_to_one, e.T_one, 1e-4);
    EXPECT_NEAR(h.T_half, e.T_half, 1e-4);
    EXPECT_LT(h.T_peak, h.T_back_to_one);
    EXPECT_LT(h.T_back_to_one, h.T_half);
    if (e.peak > 1.05) {
      EXPECT_GT(h.ratio_peak, 1.05);
    }
  }
}

TEST(MandelClosedForm, UncoupledLimitIsTerzaghi) {
  // nu_u = nu: al_n = (n - 1/2) pi, and the mean pressure 2 sum 1/al^2 exp(-al^2 T) gives
  // Terzaghi's tabulated degrees of consolidation U = 50% at T = 0.197 and 90% at 0.848.
  const auto al = mandel_roots(0.25, 0.25, 200);
  auto U = [&](double T) {
    double s = 0;
    for (const double a : al) {
      const double sn = std::sin(a), cs = std::cos(a);
      s += 2 * sn / (a - sn * cs) * (sn / a - cs) * std::exp(-a * a * T);
    }
    return 1 - s;
  };
  EXPECT_NEAR(U(0.197), 0.50, 1e-3);
  EXPECT_NEAR(U(0.848), 0.90, 1e-3);
  // centre: 4/pi sum (-1)^(n-1)/(2n-1) exp(-((2n-1) pi/2)^2 T)
  double s = 0;
  for (int n = 1; n <= 200; ++n)
    s += (n % 2 ? 1 : -1) / (2.0 * n - 1) * std::exp(-std::pow((2 * n - 1) * kPi / 2, 2) * 0.1);
  EXPECT_NEAR(mandel_series_ratio(al, 0, 0.1), 4 / kPi * s, 1e-12);
}

TEST(MandelClosedForm, MatchesFiniteDifferenceSolution) {
  // Independent: the reduced 1D problem integrated from the moduli (eta), Richardson-extrapolated
  // backward Euler, against the series (roots, coefficients) at every step from T = 1e-3 to 1.5.
  for (const MandelInputs& in : {base(), cand_a(), cand_b(), cand_c()}) {
    const MandelConstants m = mandel_constants(in);
    const double eta = moduli(in).eta, T_end = 1.5;
    const int N = 200, K = 400;
    const auto coarse = fd_centre(eta, N, K, T_end), fine = fd_centre(eta, N, 2 * K, T_end);
    double worst = 0, peak_fd = 0;
    for (int k = 1; k <= K; ++k) {
      const double T = T_end * std::pow(static_cast<double>(k) / K, 3);
      const double fd = 2 * fine[static_cast<std::size_t>(2 * k)] - coarse[static_cast<std::size_t>(k)];
      peak_fd = std::max(peak_fd, fd);
      if (T >= 1e-3) worst = std::max(worst, std::fabs(fd - mandel_series_ratio(m.alpha, 0, T)));
    }
    EXPECT_LT(worst, 1e-4);  // ~2e-5 here; -> 2e-6 at N = 400, K = 1600
    EXPECT_NEAR(peak_fd, mandel_centre_history(m).ratio_peak, 1e-4);
  }
}
