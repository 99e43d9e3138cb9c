#pragma once
// A material as the kernels see it: the parameters of parameters.md plus the constants derived
// from them once at set-up (G, nu, Biot a, the many-body coefficient, the plane-stress closure).
#include <cmath>

namespace hca {

struct Material {
  // given (SI)
  double young_modulus_Pa = 15e9;
  double bulk_modulus_Pa = 12.5e9;          // true drained bulk modulus K
  double grain_bulk_modulus_Pa = 35.7e9;    // Ks
  double density_kg_m3 = 2400;
  double compressive_strength_Pa = 70e6;    // sigma_c
  double strength_ratio = 3;                // lambda = sigma_c / sigma_t
  double porosity = 0.1;                    // phi0
  double permeability_m2 = 1e-15;           // k
  double pore_pressure_factor = 0.1;        // b
  double internal_friction = 0.57;          // beta
  double dilatancy = 0.36;                  // Lambda
  double yield_stress_Pa = 21.7e6;          // Y0, the initial yield stress
  double hardening_modulus_Pa = 0;          // h: Y = Y0 + h gamma_p
  double contact_friction = 0.5;            // mu
  int post_failure = 0;                     // law::PostFailure: 0 effective, 1 total, 2 none
  bool plasticity = false;
  bool fracture = true;
  double strength_scatter = 0;              // relative std of sigma_c per pair

  // derived (fill with derive())
  double shear_modulus_Pa = 0;   // G = 3KE/(9K - E)
  double poisson_ratio = 0;      // nu = (3K - E)/(6K)
  double biot_a = 0;             // a = 1 - K/Ks
  double lame_lambda_Pa = 0;     // lambda_L = K - 2G/3
  double many_body_c = 0;        // c = 1 - 2G/(3K) = lambda_L / K
  double k_plane_stress_Pa = 0;  // K_ps = 2GK/(lambda_L + 2G): d sigma_mean = K_ps tr2(d eps)
  double beta_plane_stress = 0;  // 1 - K/(lambda_L + 2G): weight of a dP in plane-stress sigma_mean

  void derive() {
    const double E = young_modulus_Pa, K = bulk_modulus_Pa;
    shear_modulus_Pa = 3 * K * E / (9 * K - E);
    poisson_ratio = (3 * K - E) / (6 * K);
    biot_a = 1 - K / grain_bulk_modulus_Pa;
    lame_lambda_Pa = K - 2 * shear_modulus_Pa / 3;
    many_body_c = lame_lambda_Pa / K;
    k_plane_stress_Pa = 2 * shear_modulus_Pa * K / (lame_lambda_Pa + 2 * shear_modulus_Pa);
    beta_plane_stress = 1 - K / (lame_lambda_Pa + 2 * shear_modulus_Pa);
  }
};

}  // namespace hca
