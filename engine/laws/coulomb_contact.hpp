#pragma once
// Unlinked (broken) pair, model.md 5.2: compression only, tangential force limited by Coulomb
// friction, both on the skeleton's (effective) normal stress when pore fluid is present:
//
//   sigma' = sigma + a P_gauge                (Biot; P_gauge = pair-mean P - P0; dry: sigma' = sigma)
//   sigma' > 0 (tension)  -> sigma = tau = 0   (the faces separate: an open crack carries nothing;
//                                               the model has no crack volume, so a pressure on
//                                               open faces would push them apart for free)
//   |tau| > mu |sigma'|   -> tau = mu |sigma'| sign(tau),  sigma = sigma' - a P_gauge (in contact)
#include <cmath>

namespace hca::law {

struct CoulombContact {
  double mu;
  void limit(double& sigma, double& tau, double aP_gauge) const {
    const double eff = sigma + aP_gauge;
    if (eff > 0) {
      sigma = tau = 0;
      return;
    }
    const double cap = -mu * eff;
    if (tau > cap) tau = cap;
    if (tau < -cap) tau = -cap;
  }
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
