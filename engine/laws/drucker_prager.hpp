#pragma once
// Drucker-Prager pair fracture criterion with pore pressure (seed eq. 7, model.md 5.1):
//
//   sigma_DP = 0.5 (lambda + 1) sigma_eq + 1.5 (lambda - 1)(sigma_mean + b P) >= sigma_c  -> break
//
// sigma_eq = sqrt(3 J2) of the 3D stress, sigma_mean = tr(sigma)/3, tension positive.
// Checks: uniaxial compression sigma -> sigma_DP = sigma; uniaxial tension -> lambda sigma.
#include <cmath>

namespace hca::law {

struct StressInvariants {
  double mean_Pa, eq_Pa;
  static StressInvariants of(double sxx, double syy, double szz, double sxy) {
    const double m = (sxx + syy + szz) / 3;
    const double dx = sxx - m, dy = syy - m, dz = szz - m;
    const double j2 = 0.5 * (dx * dx + dy * dy + dz * dz) + sxy * sxy;
    return {m, std::sqrt(3 * j2)};
  }
};

struct DruckerPrager {
  double lambda;  // sigma_c / sigma_t
  double equivalent(double mean_Pa, double eq_Pa, double b_P_Pa = 0) const {
    return 0.5 * (lambda + 1) * eq_Pa + 1.5 * (lambda - 1) * (mean_Pa + b_P_Pa);
  }
};

}  // namespace hca::law
