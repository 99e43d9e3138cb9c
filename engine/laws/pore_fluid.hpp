#pragma once
// Pore fluid of an element (model.md 6.1-6.2, 3.2, 11.10): the linear equation of state, the two
// pore-volume rules, and the element's coupled (P, sigma_mean, V_pore) update at fixed fluid mass.
//
//   equation of state (seed eq. 5):  P = P0 + K_fl (m / (rho0 V_pore) - 1),  floored at P >= 0
//   mean-stress closure with Biot:   d sigma_mean = K_eff tr2(d eps) - beta_eff a dP
//       plane strain: K_eff = K,    beta_eff = 1
//       plane stress: K_eff = K_ps, beta_eff = 1 - K/(lambda_L + 2G)
//   pore volume, rule "stress" (6.1a):  d V_pore / V = (1/K - 1/Ks) d sigma_mean + d theta_p
//   pore volume, rule "biot"   (6.1b):  d V_pore / V = a d theta + (a - phi)/Ks dP + d theta_p
//       d theta = tr2 (plane strain), tr2 + d eps_zz, d eps_zz = (a dP - lambda_L tr2)/(lambda_L + 2G)
//       (plane stress)
//   pair drive (3.2, true moduli):   D = c d sigma_mean - (2G/(3K)) a dP   (dry: c d sigma_mean)
//
// The update solves  P(m, V_pore(dP)) - P_applied - dP = 0  for dP exactly (V_pore is linear in
// dP, so it is a quadratic; see solve()); the fixed-strain gain
//   g = K_fl a^2 beta_eff / (phi K)        (rule "stress")
// amplifies flow-induced pressure changes by 1/(1 - g) and must stay below 1 (model.md 6.1, 11.13).
#include <cmath>

namespace hca::law {

struct PoreFluidElement {
  double K_Pa, Ks_Pa, G_Pa, lame_Pa, a;  // skeleton
  double K_eff_Pa, beta_eff;             // plane closure
  double K_fl_Pa, rho0, P0_Pa;           // fluid
  bool biot_rule, plane_stress;

  double pressure(double mass, double v_pore) const {
    return P0_Pa + K_fl_Pa * (mass / (rho0 * v_pore) - 1);
  }
  // The inverse: the fluid mass that fills v_pore at pressure P.
  double mass_at(double P, double v_pore) const {
    return rho0 * v_pore * (1 + (P - P0_Pa) / K_fl_Pa);
  }
  // Pore-volume change for a pressure change dP at strain increment tr2 (plastic part excluded).
  double dv_pore(double volume, double phi, double tr2, double dP) const {
    if (!biot_rule) return volume * (1 / K_Pa - 1 / Ks_Pa) * d_mean(tr2, dP);
    double dtheta = tr2;
    if (plane_stress) dtheta += (a * dP - lame_Pa * tr2) / (lame_Pa + 2 * G_Pa);
    return volume * (a * dtheta + (a - phi) / Ks_Pa * dP);
  }
  double d_mean(double tr2, double dP) const { return K_eff_Pa * tr2 - beta_eff * a * dP; }
  // Pore-volume change of a plastic return at fixed total strain and pressure (model.md 4.3, 6.1):
  // the rule sees the returned state, i.e. the return's change of the mean stress d_mean_ret, and
  // the dilatancy opens the pores by d theta_p:
  //   rule "stress":  dV/V = (1/K - 1/Ks) d_mean_ret + d theta_p
  //   rule "biot":    dV/V = a d theta_e + d theta_p,  d theta_e = d_mean_ret / K (elastic)
  // In plane strain d_mean_ret = -Lambda K d gamma_p = -K d theta_p, so both give
  // (1 - a) d theta_p (a/K = 1/K - 1/Ks): the skeleton's dilatancy less the grains' share.
  double dv_pore_return(double volume, double d_mean_ret, double d_theta_p) const {
    if (!biot_rule) return volume * ((1 / K_Pa - 1 / Ks_Pa) * d_mean_ret + d_theta_p);
    return volume * (a * d_mean_ret / K_Pa + d_theta_p);
  }
  double drive(double c, double dmean, double dP) const {
    return c * dmean - 2 * G_Pa / (3 * K_Pa) * a * dP;
  }

  struct Update {
    double dP, v_pore, floored;
    bool no_root = false;  // the pressure equation had no root (fixed-strain gain >= 1): dP = 0
  };
  // Pores never close completely: V_pore >= 1e-3 V (the stress rule can drive it to zero in a
  // crushed element after failure; the floor keeps the state finite and is counted).
  static double v_pore_min(double volume) { return 1e-3 * volume; }
  // dP such that the pressure of (mass, v_pore + dv_pore(dP)) equals P_applied + dP; the floor
  // P >= 0 (desaturation) caps it at dP = -P_applied. V_pore is linear in dP, V = A + B dP, so
  //   K_fl m/(rho0 (A + B x)) = c2 + x,  c2 = P_applied - P0 + K_fl
  // is the quadratic B x^2 + (A + B c2) x + (A c2 - K_fl m/rho0) = 0, whose root that stays finite
  // as B -> 0 is x = c/q, q = -(b + sign(b) sqrt(b^2 - 4 B c))/2 (no cancellation).
  // Pore-volume change per unit pressure change at fixed strain, B = dV_pore/dP. With the "stress"
  // rule the fixed-strain gain g = -K_fl m B/(rho0 V_pore^2) grows as the pores close
  // (g ~ 1/phi); at g >= 1 the element's undrained stiffness K_eff/(1 - g) turns negative and the
  // element generates energy (model.md 6.1). B is capped so that g <= kMaxGain: an element whose
  // pores were crushed to a quarter of phi0 after failure stays stable.
  static constexpr double kMaxGain = 0.9;
  double dv_dP(double mass, double v_pore, double volume, double phi) const {
    const double B = dv_pore(volume, phi, 0.0, 1.0);
    const double g = -K_fl_Pa * mass * B / (rho0 * v_pore * v_pore);
    return g > kMaxGain ? B * kMaxGain / g : B;
  }
  Update solve(double mass, double v_pore, double volume, double phi, double tr2,
               double P_applied) const {
    return solve(mass, v_pore, volume, phi, tr2, P_applied, dv_dP(mass, v_pore, volume, phi));
  }
  // The same with B = dv_dP(...) given (the element stage computes it once per step).
  Update solve(double mass, double v_pore, double volume, double phi, double tr2,
               double P_applied, double B) const {
    const double vmin = v_pore_min(volume);
    const double A = v_pore + dv_pore(volume, phi, tr2, 0.0);
    const double c2 = P_applied - P0_Pa + K_fl_Pa;
    const double b = A + B * c2, c = A * c2 - K_fl_Pa * mass / rho0;
    const double disc = b * b - 4 * B * c;
    double dP;
    if (disc < 0 || !(b != 0)) {
      dP = 0;  // no root: the fixed-strain gain exceeds 1 (counted as a floor below)
    } else {
      const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
      dP = c / q;
    }
    if (!std::isfinite(dP)) dP = 0;
    bool floored = disc < 0;
    if (P_applied + dP < 0) {
      dP = -P_applied;
      floored = true;
    }
    const double vp = A + B * dP;
    if (vp < vmin) floored = true;
    return {dP, std::max(vmin, vp), floored ? 1.0 : 0.0, disc < 0 || !(b != 0)};
  }
  // Fixed-strain storage ds = d m / d P (kg/Pa): how much mass a pressure rise takes up, feedback
  // included (rule "stress": (1 - g) rho V_pore / K_fl).
  double storage(double mass, double v_pore, double volume, double phi) const {
    return storage_with(mass, v_pore, dv_dP(mass, v_pore, volume, phi));
  }
  // dP = K_fl/(rho0 vp) dm - K_fl m/(rho0 vp^2) B dP  ->  dm/dP = (rho0 vp/K_fl)(1 + K_fl m B/(rho0 vp^2))
  double storage_with(double mass, double v_pore, double B) const {
    const double s = rho0 * v_pore / K_fl_Pa + mass * B / v_pore;
    return std::max(s, 0.05 * rho0 * v_pore / K_fl_Pa);  // the gain is capped at 0.9 in B anyway
  }
};

}  // namespace hca::law
