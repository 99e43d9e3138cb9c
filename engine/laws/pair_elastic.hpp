#pragma once
// Many-body pair law of the movable cellular automata (model.md 3.1-3.2), dry and elastic.
//
// For the pair (i, j) with equal half-distances q_ij = q_ji = r/2, Newton's third law
// (d sigma_ij = d sigma_ji) fixes the split of the centre-distance change between the elements:
//
//   d sigma = k d_r/r + w_i D_i + w_j D_j,     d tau = k d_l/r
//   k   = 2 (2G_i)(2G_j)/(2G_i + 2G_j)          (= 2G for equal materials)
//   w_i = G_j/(G_i + G_j)                       (= 1/2 for equal materials)
//   D   = c d sigma_mean (dry),  c = 1 - 2G/(3K);  with pore pressure D = c d sigma_mean - (2G/3K) a dP
//
// With d sigma_mean from Hooke's law this reproduces exact isotropic Hooke elasticity on a
// hexagonal packing (verification.md sec. 1, the patch test).
namespace hca::law {

struct PairElastic {
  double k_Pa, w_i, w_j;

  static PairElastic between(double G_i, double G_j) {
    const double A = 2 * G_i, B = 2 * G_j;
    return {2 * A * B / (A + B), B / (A + B), A / (A + B)};
  }
  double d_sigma(double dr_r, double drive_i, double drive_j) const {
    return k_Pa * dr_r + w_i * drive_i + w_j * drive_j;
  }
  double d_tau(double dl_r) const { return k_Pa * dl_r; }
  // The stresses after the step, sigma0 + d sigma and tau0 + d tau (the pair loop's form: summed
  // left to right, so a stored state advances by exactly these operations).
  double sigma_after(double sigma0, double dr_r, double drive_i, double drive_j) const {
    return sigma0 + k_Pa * dr_r + w_i * drive_i + w_j * drive_j;
  }
  double tau_after(double tau0, double dl_r) const { return tau0 + k_Pa * dl_r; }
};

}  // namespace hca::law
