#pragma once
// Eq. 15, the constrained shear band's strength law (model.md sec. 8),
//   tau_c = tau0 + tau1 / (1 + (c1 A')^(-p)) + tau2 exp(-c2 A'),
// fitted to one curve tau_c(A') with what the fit alone does not give: the limits tau0 + tau1
// (A' -> infinity) and tau0 + tau2 (A' -> 0), A'_crit (an interior minimum of the fitted law), their
// bootstrap errors, and which parameters the data identify (eq15_identifiability_rule()). Where the
// exp term is not identified (no rise at small A' to carry it), the fit with tau2 = 0 (eq. 13's shape
// in A') gives the limits, c1 and p; given the measured A' -> infinity limit (the k = 0 run), that fit
// holds tau0 + tau1 at it.
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "fit/fit_law.hpp"
#include "fit/table.hpp"

namespace hca::fit {

// A quantity derived from the fitted parameters, with the spread of its bootstrap replicates.
struct Derived {
  double value = 0, error = 0, lo95 = 0, hi95 = 0;  // error: standard deviation over the replicates
  bool identified = false;
};

struct Eq15Fit {
  FitResult full, reduced;   // all six parameters; tau2 = 0 (when the exp term is not identified)
  bool has_reduced = false;
  bool anchored = false;     // reduced is eq. 13 (`logistic`) with sigma_min = tau0 + tau1 held at the anchor
  std::vector<std::string> identified, unidentified;  // of the full fit's six parameters
  Derived high, low, crit;                            // tau0 + tau1, tau0 + tau2, A'_crit (NaN: none)
  Derived high_full, low_full;                        // tau0 + tau1 and tau0 + tau2 of the full fit
  Derived c1, p, c2;                                  // from the fit in `used`
  std::string used;  // "eq. 15", "eq. 15 with τ2 = 0" or "eq. 15 with τ2 = 0 and τ0 + τ1 = τc(k = 0)"
};

// Fits the table's columns a_fluid_shear_Pa (x = A', Pa) and strength_Pa (tau_c, Pa) with
// `bootstrap` case-resampling replicates (at least 10 for the derived errors); anchor_high_Pa: the
// measured tau_c of k = 0 (NaN: none). Throws FitError.
Eq15Fit fit_eq15(const Table& table, int bootstrap, double anchor_high_Pa = NAN, std::uint64_t seed = 1);

// An interior minimum of eq. 15 with parameters theta over [lo, hi] (a log grid of 801 points):
// its A', or NaN when the lowest value is at an end of the range or the law rises by less than
// 1e-6 of its level on either side.
double eq15_interior_minimum(const std::vector<double>& theta, double lo, double hi);

// The identifiability rule in words (for reports).
std::string eq15_identifiability_rule();

// n log-spaced points from lo to hi, both included.
std::vector<double> log_grid(double lo, double hi, int n);

}  // namespace hca::fit
