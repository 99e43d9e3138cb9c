#pragma once
// Unlinked (broken) pair, model.md 5.2: compression only, tangential force limited by Coulomb
// friction.
//
//   sigma > 0 (tension)  -> sigma = tau = 0        (the faces separate)
//   |tau| > mu |sigma|   -> tau = mu |sigma| sign(tau)
#include <cmath>

namespace hca::law {

struct CoulombContact {
  double mu;
  void limit(double& sigma, double& tau) const {
    if (sigma > 0) {
      sigma = 0;
      tau = 0;
      return;
    }
    const double cap = -mu * sigma;
    if (tau > cap) tau = cap;
    if (tau < -cap) tau = -cap;
  }
};

}  // namespace hca::law
