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
#include <cstdint>

namespace hca::law {

// What a broken pair carries (solid.post_failure, model.md 11b item 14; docs/model.md):
//   effective  compression and Coulomb friction on the effective normal stress sigma + a P_gauge
//              (an open crack, sigma' > 0, carries nothing)
//   total      compression and Coulomb friction on the total normal stress (the pore pressure is
//              ignored in the contact)
//   none       nothing: a broken pair transmits no force
enum class PostFailure : std::uint8_t { effective = 0, total = 1, none = 2 };

// A pair between two materials follows the weaker of their rules: none if either is none, total
// only if both are total, effective otherwise.
inline PostFailure weaker(PostFailure a, PostFailure b) {
  if (a == PostFailure::none || b == PostFailure::none) return PostFailure::none;
  if (a == PostFailure::total && b == PostFailure::total) return PostFailure::total;
  return PostFailure::effective;
}

struct CoulombContact {
  double mu;
  // The broken pair's limit under `rule`; returns whether the pair is in contact (transmits force).
  bool apply(PostFailure rule, double& sigma, double& tau, double aP_gauge) const {
    switch (rule) {
      case PostFailure::effective: limit(sigma, tau, aP_gauge); return sigma + aP_gauge < 0;
      case PostFailure::total: limit(sigma, tau); return sigma < 0;
      case PostFailure::none: sigma = tau = 0; return false;
    }
    return false;
  }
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
