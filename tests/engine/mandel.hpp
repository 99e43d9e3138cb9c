#pragma once
// Closed-form solution of Mandel's problem (plane strain), the reference for the engine's
// poroelastic tests. Header-only; depends on <cmath>, <vector>, <stdexcept> only.
//
// Problem: a long (plane-strain, eps_zz = 0) poroelastic slab -a < x < a, -b < y < b, squeezed at
// t = 0 by rigid, frictionless, impermeable platens at y = +-b carrying the compressive force 2F
// per unit length (mean applied stress sigma = F/a) and held; the faces x = +-a are traction free
// and drained (p = ambient). The pore pressure is uniform in y and given by (Cheng & Detournay
// 1988, Int. J. Numer. Anal. Meth. Geomech. 12, 551; Abousleiman, Cheng, Cui, Detournay, Roegiers
// 1996, Geotechnique 46, 187, eq. 9; Detournay & Cheng 1993, "Fundamentals of poroelasticity",
// sec. 6.3):
//
//   p(x,t) = (2 F B (1+nu_u) / (3a)) sum_n  sin(al_n) / (al_n - sin(al_n) cos(al_n))
//                                         * (cos(al_n x/a) - cos(al_n)) exp(-al_n^2 c t / a^2)
//   tan(al_n) = ((1 - nu) / (nu_u - nu)) al_n,                 n = 1, 2, ...
//
// and at t = 0+ it is uniform: p0 = F B (1+nu_u)/(3a) = sigma B (1+nu_u)/3 (undrained, plane
// strain: sigma_zz = nu_u (sigma_xx + sigma_yy), p = -B sigma_kk/3). So p/p0 = 2 sum_n (...).
//
// Material (Biot, 3D moduli; plane strain only constrains eps_zz = 0):
//   K    drained bulk modulus, G shear modulus (E = 9KG/(3K+G)), biot_a = a_B, M Biot modulus,
//   nu   = (3K - 2G) / (2(3K + G))          drained Poisson ratio
//   K_u  = K + a_B^2 M                      undrained bulk modulus
//   nu_u = (3K_u - 2G) / (2(3K_u + G))      undrained Poisson ratio
//   B    = a_B M / K_u                      Skempton coefficient
//   c    = kappa M (K + 4G/3) / (K_u + 4G/3) = kappa / S,  S = 1/M + a_B^2/(K + 4G/3)
//        consolidation coefficient, kappa = k/eta the mobility (Detournay & Cheng 1993, eqs. 51-52
//        and 86; identical to their c = 2 kappa B^2 G (1-nu)(1+nu_u)^2 / (9 (1-nu_u)(nu_u-nu)),
//        the form quoted by Cheng & Detournay 1988 and Abousleiman et al. 1996; the tests check
//        the identity numerically).
//
// Roots: with C = (1-nu)/(nu_u-nu) > 1 (nu_u < 1), g(al) = tan(al) - C al is convex on each branch
// [(n-1) pi, (n-1/2) pi) of tan (g'' = 2 sec^2 tan >= 0), g((n-1) pi) <= 0 and g -> +inf at
// (n-1/2) pi, so there is exactly one root al_n in ((n-1) pi, (n-1/2) pi) (for n = 1 the root 0
// is excluded: g'(0) = 1 - C < 0), and none in ((n-1/2) pi, n pi) where tan < 0 < C al. The
// roots are found by bisection of the continuous h(al) = (nu_u-nu) sin(al) - (1-nu) al cos(al)
// (same zeros, no poles) on that bracket, to machine precision. In the uncoupled limit
// nu_u -> nu (B -> 0 or a_B -> 0) al_n -> (n-1/2) pi and the series is Terzaghi's 1D consolidation.
//
// Series accuracy: the terms at x = 0 alternate in sign with magnitude ~ (2/al_n) exp(-al_n^2 T),
// T = c t / a^2, so the truncation error after N terms is below (2/al_{N+1}) exp(-al_{N+1}^2 T).
// With N = 200 (al_201 ~ 630) that is < 1e-4 for T >= 1e-5 (checked against 20000 terms in
// test_mandel_closed_form.cpp). At T = 0 the series converges only conditionally (error ~ 1/N):
// the functions below return the exact t = 0+ value 1 for |x| < a at t == 0.
// Note the true ratio itself departs from 1 as ~ sqrt(T) at early times (Mandel-Cryer effect:
// the drained rim softens, the rigid platens shed load onto the core).
//
// The engine's pore-volume rule "biot", d V_pore / V = a_B d theta + (a_B - phi0)/Ks dP, with the
// linear fluid equation of state (bulk modulus K_fl) gives the fluid-content change
// d zeta = a_B d theta + (phi0/K_fl + (a_B - phi0)/Ks) dP, i.e. 1/M = phi0/K_fl + (a_B - phi0)/Ks
// (biot_modulus below).
#include <cmath>
#include <stdexcept>
#include <vector>

namespace hca::test {

struct MandelInputs {
  double K_Pa;               // drained bulk modulus (3D, true)
  double G_Pa;               // shear modulus
  double biot_a;             // Biot coefficient a_B in (0, 1]
  double biot_modulus_Pa;    // M
  double mobility_m2_Pa_s;   // kappa = k / eta
  double half_width_m;       // a: drained faces at x = +-a
};

// 1/M = phi0/K_fl + (a - phi0)/Ks (pore-volume rule "biot", linear fluid).
inline double biot_modulus(double phi0, double K_fl, double a, double Ks) {
  if (!(phi0 > 0 && phi0 < 1) || !(K_fl > 0) || !(Ks > 0) || !(a >= phi0 && a <= 1))
    throw std::invalid_argument("biot_modulus: need 0 < phi0 <= a <= 1, K_fl > 0, Ks > 0");
  return 1 / (phi0 / K_fl + (a - phi0) / Ks);
}

// Shear modulus from the engine's inputs: G = 3KE/(9K - E).
inline double shear_modulus(double E, double K) { return 3 * K * E / (9 * K - E); }

struct MandelConstants {
  double nu;             // drained Poisson ratio
  double K_u_Pa;         // undrained bulk modulus
  double nu_u;           // undrained Poisson ratio
  double B;              // Skempton coefficient
  double storage_1_Pa;   // S = 1/M + a_B^2/(K + 4G/3) (uniaxial-strain storage)
  double c_m2_s;         // consolidation coefficient kappa / S
  double p0_per_stress;  // p0 / sigma = B (1 + nu_u) / 3, sigma = F/a the applied stress
  double time_scale_s;   // a^2 / c: t = T a^2 / c
  std::vector<double> alpha;  // the first N roots of tan(al) = ((1-nu)/(nu_u-nu)) al
};

// The first n positive roots of tan(al) = ((1-nu)/(nu_u-nu)) al (see the header comment).
inline std::vector<double> mandel_roots(double nu, double nu_u, int n) {
  if (n < 1) throw std::invalid_argument("mandel_roots: need n >= 1");
  if (!(nu_u >= nu) || !(nu_u < 1)) throw std::invalid_argument("mandel_roots: need nu <= nu_u < 1");
  const double pi = std::acos(-1.0);
  std::vector<double> r(static_cast<std::size_t>(n));
  const double d = nu_u - nu, e = 1 - nu;
  for (int k = 1; k <= n; ++k) {
    double hi = (k - 0.5) * pi;
    if (d <= 1e-15 * e) {  // uncoupled: the roots of cos(al)
      r[static_cast<std::size_t>(k - 1)] = hi;
      continue;
    }
    auto h = [&](double x) { return d * std::sin(x) - e * x * std::cos(x); };
    double lo = (k - 1) * pi;
    const bool hi_pos = h(hi) > 0;
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      if (mid <= lo || mid >= hi) break;
      ((h(mid) > 0) == hi_pos ? hi : lo) = mid;
    }
    r[static_cast<std::size_t>(k - 1)] = 0.5 * (lo + hi);
  }
  return r;
}

inline MandelConstants mandel_constants(const MandelInputs& in, int n_roots = 200) {
  const double K = in.K_Pa, G = in.G_Pa, aB = in.biot_a, M = in.biot_modulus_Pa;
  if (!(K > 0) || !(G > 0) || !(aB > 0 && aB <= 1) || !(M > 0) || !(in.mobility_m2_Pa_s > 0) ||
      !(in.half_width_m > 0))
    throw std::invalid_argument("mandel_constants: need K, G, M, mobility, half width > 0, 0 < a <= 1");
  MandelConstants m;
  m.nu = (3 * K - 2 * G) / (2 * (3 * K + G));
  m.K_u_Pa = K + aB * aB * M;
  m.nu_u = (3 * m.K_u_Pa - 2 * G) / (2 * (3 * m.K_u_Pa + G));
  m.B = aB * M / m.K_u_Pa;
  m.storage_1_Pa = 1 / M + aB * aB / (K + 4 * G / 3);
  m.c_m2_s = in.mobility_m2_Pa_s / m.storage_1_Pa;
  m.p0_per_stress = m.B * (1 + m.nu_u) / 3;
  m.time_scale_s = in.half_width_m * in.half_width_m / m.c_m2_s;
  m.alpha = mandel_roots(m.nu, m.nu_u, n_roots);
  return m;
}

// p(x,t)/p0 in dimensionless form: xi = x/a, T = c t / a^2, the plain truncated series over the
// given roots (no special case at T = 0).
inline double mandel_series_ratio(const std::vector<double>& alpha, double xi, double T) {
  double s = 0;
  for (const double al : alpha) {
    const double sn = std::sin(al), cs = std::cos(al);
    s += sn / (al - sn * cs) * (std::cos(al * xi) - cs) * std::exp(-al * al * T);
  }
  return 2 * s;
}

// d(p/p0)/dT of the series (for locating the maximum).
inline double mandel_series_ratio_dT(const std::vector<double>& alpha, double xi, double T) {
  double s = 0;
  for (const double al : alpha) {
    const double sn = std::sin(al), cs = std::cos(al);
    s -= al * al * sn / (al - sn * cs) * (std::cos(al * xi) - cs) * std::exp(-al * al * T);
  }
  return 2 * s;
}

// (p(x,t) - P_ambient) / p0 under the step load applied at t = 0 and held; |x| <= a, t >= 0.
// At t == 0 returns the exact t = 0+ value (1 inside, 0 on the drained faces).
inline double mandel_pressure_ratio(const MandelInputs& in, double x_m, double t_s, int terms = 200) {
  if (!(t_s >= 0)) throw std::invalid_argument("mandel_pressure_ratio: need t >= 0");
  const double xi = x_m / in.half_width_m;
  if (!(std::fabs(xi) <= 1)) throw std::invalid_argument("mandel_pressure_ratio: need |x| <= a");
  const MandelConstants m = mandel_constants(in, terms);
  if (t_s == 0) return std::fabs(xi) < 1 ? 1.0 : 0.0;
  return mandel_series_ratio(m.alpha, xi, t_s / m.time_scale_s);
}

inline double mandel_centre_pressure_ratio(const MandelInputs& in, double t_s, int terms = 200) {
  return mandel_pressure_ratio(in, 0.0, t_s, terms);
}

// The centre history in dimensionless time T = c t / a^2: its maximum (Mandel-Cryer overshoot)
// and the times at which it falls back through 1 and through 0.5.
struct MandelCentreHistory {
  double T_peak, ratio_peak;  // max_T p(0,T)/p0 and where
  double T_back_to_one;       // p(0,T)/p0 = 1 after the peak
  double T_half;              // p(0,T)/p0 = 0.5
};

// Uses the roots in m (200 are plenty: every T involved is >= 1e-4).
inline MandelCentreHistory mandel_centre_history(const MandelConstants& m) {
  const auto& al = m.alpha;
  auto f = [&](double T) { return mandel_series_ratio(al, 0.0, T); };
  auto df = [&](double T) { return mandel_series_ratio_dT(al, 0.0, T); };
  // The centre rises from 1 at T = 0+ (df > 0 at once), peaks once (at T ~ 0.04-0.07 for the
  // materials of the engine tests), then decays to 0. The scan starts at T = 1e-4, where even the
  // derivative of a 200-term series is converged (its tail ~ 2 al exp(-al^2 T) < 1e-14).
  double lo = 1e-4, hi = lo;
  if (!(df(lo) > 0)) throw std::runtime_error("mandel_centre_history: no early rise");
  while (df(hi) > 0) {
    lo = hi;
    hi *= 1.5;
    if (hi > 100) throw std::runtime_error("mandel_centre_history: no peak found");
  }
  for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (df(mid) > 0 ? lo : hi) = mid;
  }
  MandelCentreHistory h;
  h.T_peak = 0.5 * (lo + hi);
  h.ratio_peak = f(h.T_peak);
  auto cross = [&](double level) {  // f decreasing after the peak
    double a = h.T_peak, b = h.T_peak;
    while (f(b) > level) b *= 1.5;
    for (int it = 0; it < 200 && b - a > 1e-15 * b; ++it) {
      const double mid = 0.5 * (a + b);
      (f(mid) > level ? a : b) = mid;
    }
    return 0.5 * (a + b);
  };
  h.T_back_to_one = cross(1.0);
  h.T_half = cross(0.5);
  return h;
}

}  // namespace hca::test
