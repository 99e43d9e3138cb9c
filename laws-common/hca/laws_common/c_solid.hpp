#pragma once
// The skeleton factor C_solid of the paper's eq. 12 (model.md sec. 8), in both readings, with one
// modulus convention for the engine (its c_solid_* outcomes) and the fitter (fit/collapse.cpp,
// fit/c_solid_form.cpp), which is why it lives here, below both: eq. 12 is evaluated as printed,
// with the paper's "K", which is 3 x the true drained bulk modulus K_b (model.md 3.2, 10.1):
//
//   K_seed = 3 K_b
//   main reading:        C = E a phi0^(2/3) / K_seed * b / sqrt(sigma_c)        [Pa^-1/2]
//   alternative reading: C = E^2 a / (phi0 K_seed^3) * b sqrt(sigma_c)           [Pa^-1/2]
//
// (Before this convention the fitter used K_b: its C_solid was 3x (main) and 27x (alternative)
// the engine's; the exponents of a power-law collapse do not depend on it.)
#include <cmath>

namespace hca::law {

struct CSolid {
  static constexpr double kSeedModulusFactor = 3.0;  // K_seed / K_b
  static double seed_bulk_modulus(double K_b) { return kSeedModulusFactor * K_b; }
  static double main(double E, double a, double phi0, double K_b, double b, double sigma_c) {
    return E * a * std::pow(phi0, 2.0 / 3) / seed_bulk_modulus(K_b) * b / std::sqrt(sigma_c);
  }
  static double alternative(double E, double a, double phi0, double K_b, double b, double sigma_c) {
    const double Ks = seed_bulk_modulus(K_b);
    return E * E * a / (phi0 * Ks * Ks * Ks) * b * std::sqrt(sigma_c);
  }
};

}  // namespace hca::law
