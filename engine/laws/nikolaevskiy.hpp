#pragma once
// Element plasticity (model.md 4.1-4.3): Mises-Schleicher yield with pore pressure and the
// non-associated Nikolaevskiy flow rule with dilatancy Lambda, by radial return.
//
//   f = beta (sigma_mean + b P) + tau - Y(gamma_p),   tau = sigma_eq / sqrt(3) = sqrt(J2)
//   Y(gamma_p) = Y0 + h gamma_p                       (linear strain hardening; h = 0: ideal)
//   plane strain (3D return, sigma_zz tracked):
//     d gamma_p = f_tr / (G + beta Lambda K + h)
//     tau_fin = tau_tr - G d gamma_p,   sigma_mean_fin = sigma_mean_tr - Lambda K d gamma_p
//     d theta_p = Lambda d gamma_p (dilation)
//     M = tau_fin / tau_tr: deviatoric parts scale by M about the mean stress
//   plane stress (sigma_zz = 0 kept; no dilatancy): the in-plane stress scales by M as a whole,
//     f(M sigma) = 0  ->  M = (Y - beta b P) / (beta sigma_mean_tr + tau_tr),  Y = Y(gamma_p) at
//     the step's start (the hardening of the step itself lags one step)
namespace hca::law {

struct ReturnResult {
  bool yielded = false;
  double M = 1;               // scale of deviatoric (plane strain) or total (plane stress) stress
  double mean_fin_Pa = 0;     // sigma_mean after the return
  double d_gamma_p = 0;       // plastic shear-strain intensity increment
  double d_theta_p = 0;       // plastic volume strain increment
};

struct Nikolaevskiy {
  double G_Pa, K_Pa, beta, Lambda, Y_Pa;  // Y_Pa = Y0
  double h_Pa = 0;                        // hardening modulus

  double yield_stress(double gamma_p) const { return Y_Pa + h_Pa * gamma_p; }
  double yield(double mean_Pa, double tau_Pa, double bP_Pa, double gamma_p = 0) const {
    return beta * (mean_Pa + bP_Pa) + tau_Pa - yield_stress(gamma_p);
  }
  ReturnResult plane_strain(double mean_tr, double tau_tr, double bP, double gamma_p = 0) const {
    ReturnResult r;
    r.mean_fin_Pa = mean_tr;
    const double f = yield(mean_tr, tau_tr, bP, gamma_p);
    if (f <= 0 || tau_tr <= 0) return r;
    r.yielded = true;
    r.d_gamma_p = f / (G_Pa + beta * Lambda * K_Pa + h_Pa);
    double tau_fin = tau_tr - G_Pa * r.d_gamma_p;
    if (tau_fin < 0) tau_fin = 0;
    r.M = tau_fin / tau_tr;
    r.mean_fin_Pa = mean_tr - Lambda * K_Pa * r.d_gamma_p;
    r.d_theta_p = Lambda * r.d_gamma_p;
    return r;
  }
  ReturnResult plane_stress(double mean_tr, double tau_tr, double bP, double gamma_p = 0) const {
    ReturnResult r;
    r.mean_fin_Pa = mean_tr;
    const double f = yield(mean_tr, tau_tr, bP, gamma_p);
    const double den = beta * mean_tr + tau_tr;
    if (f <= 0 || den <= 0) return r;
    r.yielded = true;
    r.M = (yield_stress(gamma_p) - beta * bP) / den;
    if (r.M < 0) r.M = 0;
    r.mean_fin_Pa = r.M * mean_tr;
    r.d_gamma_p = (1 - r.M) * tau_tr / G_Pa;
    return r;
  }
};

}  // namespace hca::law
