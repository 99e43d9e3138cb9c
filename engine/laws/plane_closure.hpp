#pragma once
// 2D closures of the element's mean-stress increment (model.md 3.4, 11.10), dry:
//
//   plane strain (eps_zz = 0):   d sigma_mean = K tr2(d eps),    d sigma_zz = c d sigma_mean
//   plane stress (sigma_zz = 0): d sigma_mean = K_ps tr2(d eps), K_ps = 2GK/(lambda_L + 2G)
//
// sigma_mean is the 3D mean stress (xx + yy + zz)/3, tension positive.
#include "engine/material.hpp"

namespace hca::law {

struct PlaneStrainClosure {
  double K_Pa, c;
  explicit PlaneStrainClosure(const Material& m) : K_Pa(m.bulk_modulus_Pa), c(m.many_body_c) {}
  double d_mean(double tr2) const { return K_Pa * tr2; }
  double d_zz(double d_mean_Pa) const { return c * d_mean_Pa; }
};

struct PlaneStressClosure {
  double K_ps_Pa;
  explicit PlaneStressClosure(const Material& m) : K_ps_Pa(m.k_plane_stress_Pa) {}
  double d_mean(double tr2) const { return K_ps_Pa * tr2; }
};

}  // namespace hca::law
