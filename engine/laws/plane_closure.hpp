#pragma once
// 2D closures of the element's mean-stress increment (model.md 3.4, 11.10), dry:
//
//   plane strain (eps_zz = 0):   d sigma_mean = K tr2(d eps),    d sigma_zz = c d sigma_mean
//   plane stress (sigma_zz = 0): d sigma_mean = K_ps tr2(d eps), K_ps = 2GK/(lambda_L + 2G)
//
// sigma_mean is the 3D mean stress (xx + yy + zz)/3, tension positive. K is the drained bulk
// modulus, c = 1 - 2G/(3K) the many-body coefficient (Material::many_body_c), K_ps the plane-stress
// modulus (Material::k_plane_stress_Pa); ElementLaws (engine/simulation.cpp) builds them from the
// material's fields.
namespace hca::law {

struct PlaneStrainClosure {
  double K_Pa, c;
  double d_mean(double tr2) const { return K_Pa * tr2; }
  double d_zz(double d_mean_Pa) const { return c * d_mean_Pa; }
};

struct PlaneStressClosure {
  double K_ps_Pa;
  double d_mean(double tr2) const { return K_ps_Pa * tr2; }
};

}  // namespace hca::law
