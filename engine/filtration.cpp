// Pore fluid: set-up of the fluid columns and boundaries, and the filtration stage (model.md
// 6.3-6.6): mass transfer between neighbours and to drained faces, explicit with sub-steps or
// implicit (backward Euler, Eigen's conjugate gradients preconditioned by a reused sparse
// Cholesky factorization). Mass moves only pairwise or across a drained face, so a closed sample
// conserves it to rounding.
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "engine/simulation.hpp"

namespace hca {

namespace {

// Preconditioner for the backward-Euler filtration matrix A = S + dt rho L (storage plus the
// conductance Laplacian): the exact inverse of a nearby matrix A0, as a sparse Cholesky
// factorization A0 = L L^T kept across steps. The pattern of A never changes; its values drift
// slowly with the densities and storages (and jump where pores close). A0 is refactorized when
// some entry of A has moved by more than kRefactorDrift relative to A0; in between, CG on
// A0^-1 A converges in a few iterations. The solution is CG's, to the same tolerance as before:
// the preconditioner changes the work, not the answer.
struct ReusedCholesky {
  static constexpr double kRefactorDrift = 0.05;
  using Matrix = Eigen::SparseMatrix<double>;
  Eigen::SimplicialLLT<Matrix, Eigen::Lower, Eigen::AMDOrdering<int>> llt;
  Eigen::VectorXd reference;  // A0's values, in A's compressed storage order
  bool analyzed = false;
  std::int64_t factorizations = 0;

  ReusedCholesky() = default;
  template <class M> ReusedCholesky& analyzePattern(const M&) { return *this; }
  template <class M> ReusedCholesky& factorize(const M& A) { return compute(A); }
  template <class M> ReusedCholesky& compute(const M& A) {
    const auto values = Eigen::Map<const Eigen::VectorXd>(A.valuePtr(), A.nonZeros());
    bool fresh = analyzed && reference.size() == values.size();
    if (fresh)
      for (Eigen::Index k = 0; k < values.size() && fresh; ++k)
        fresh = std::abs(values[k] - reference[k]) <= kRefactorDrift * std::abs(reference[k]);
    if (fresh) return *this;
    if (!analyzed) {
      llt.analyzePattern(A);
      analyzed = true;
    }
    llt.factorize(A);
    reference = values;
    ++factorizations;
    return *this;
  }
  template <class Rhs> Eigen::VectorXd solve(const Rhs& b) const { return llt.solve(b); }
  Eigen::ComputationInfo info() const { return llt.info(); }
};

}  // namespace

struct Simulation::ImplicitFiltration {
  Eigen::SparseMatrix<double> A;
  std::vector<double*> diag;           // A(i, i)
  std::vector<double*> off_ij, off_ji; // A(i, j), A(j, i) per pair
  Eigen::VectorXd rhs, x;
  Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper, ReusedCholesky> cg;
  // SimOptions::reuse_factorization = false (benchmarks): Eigen's default, a Jacobi preconditioner
  Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper> cg_jacobi;
  bool reuse = true;
};

law::PoreFluidElement Simulation::pore_fluid_law(const Material& m) const {
  const FluidParams& f = *scene_.fluid;
  const bool ps = scene_.plane == Plane::stress;
  law::PoreFluidElement pf{};
  pf.K_Pa = m.bulk_modulus_Pa;
  pf.Ks_Pa = m.grain_bulk_modulus_Pa;
  pf.G_Pa = m.shear_modulus_Pa;
  pf.lame_Pa = m.lame_lambda_Pa;
  pf.a = m.biot_a;
  pf.K_eff_Pa = ps ? m.k_plane_stress_Pa : m.bulk_modulus_Pa;
  pf.beta_eff = ps ? m.beta_plane_stress : 1.0;
  pf.K_fl_Pa = f.bulk_modulus_Pa;
  pf.rho0 = f.density_kg_m3;
  pf.P0_Pa = f.initial_pressure_Pa;
  pf.biot_rule = f.biot_rule;
  pf.plane_stress = ps;
  if (!stages_.mechanics) pf.K_eff_Pa = 0;  // rigid skeleton: pore volumes fixed
  return pf;
}

void Simulation::setup_fluid() {
  const FluidParams& f = *scene_.fluid;
  const std::size_t N = e_.size(), P = p_.size();
  const double d = lattice_.d;
  e_.pore_volume.resize(N);
  e_.fluid_mass.resize(N);
  e_.pore_pressure.assign(N, f.initial_pressure_Pa);
  e_.pressure_applied.assign(N, f.initial_pressure_Pa);
  e_.boundary_conductance.assign(N, 0.0);
  e_.storage.assign(N, 0.0);
  e_.density.assign(N, 0.0);
  e_.reservoir.assign(N, 0);
  e_.hold_pressure.assign(N, f.boundary_pressure_Pa);
  e_.floored.assign(N, 0);

  const double eta = f.viscosity_Pa_s;
  e_.permeability.resize(N);
  for (std::size_t i = 0; i < N; ++i) e_.permeability[i] = materials_[e_.material[i]].permeability_m2;
  // filtration runs if any material is permeable (k = 0 everywhere: undrained, no stage)
  stages_.filtration = false;
  for (const auto& m : materials_) stages_.filtration = stages_.filtration || m.permeability_m2 > 0;
  // conductance of a pair: S k_ij / (eta r0), k_ij the harmonic mean of the two elements' k
  p_.conductance.assign(P, 0.0);
  if (stages_.filtration)
    for (std::size_t q = 0; q < P; ++q) {
      const double ki = e_.permeability[p_.i[q]], kj = e_.permeability[p_.j[q]];
      const double kij = (ki > 0 && kj > 0) ? 2 * ki * kj / (ki + kj) : 0.0;
      p_.conductance[q] = p_.area[q] * kij / (eta * d);
    }
  // conductance of a missing neighbour's half-link across a face, of the element's own k
  auto face_conductance = [&](std::size_t i) { return p_.area[0] * e_.permeability[i] / (eta * d); };

  // Faces (docs/model.md "Fluid boundaries"): each missing neighbour across a drained face is a
  // ghost at the reservoir pressure mirrored antisymmetrically, i.e. conductance 2C to the
  // reservoir; elements centred on a drained lateral face (the long rows' ends) are held at the
  // reservoir pressure. Rows next to an impermeable platen lack two diagonals that carried 1/6
  // of the x-Laplacian (bulk: in-row C d^2 + diagonals C d^2/2; such a row: C d^2 + C d^2/4):
  // their in-row conductances are scaled by 1.25 so that the x-diffusion is the bulk's.
  std::vector<int> row_count(lattice_.rows, 0);
  std::vector<double> row_min(lattice_.rows, 1e300), row_max(lattice_.rows, -1e300);
  for (std::size_t i = 0; i < N; ++i) {
    const int r = lattice_.row[i];
    ++row_count[r];
    row_min[r] = std::min(row_min[r], lattice_.x[i]);
    row_max[r] = std::max(row_max[r], lattice_.x[i]);
  }
  const int top = lattice_.rows - 1;
  auto impermeable_row = [&](int r) {
    auto closed = [](FluidFace face) {
      return face == FluidFace::impermeable || face == FluidFace::held;
    };
    return (r == 0 && closed(f.bottom)) || (r == top && closed(f.top));
  };
  const double row_fix = 1.25;
  if (stages_.filtration)
    for (std::size_t q = 0; q < P; ++q) {
      const int ri = lattice_.row[p_.i[q]], rj = lattice_.row[p_.j[q]];
      if (ri == rj && impermeable_row(ri)) p_.conductance[q] *= row_fix;
    }
  for (std::size_t i = 0; i < N; ++i) {
    const int r = lattice_.row[i];
    const bool long_row = !lattice_.periodic_x && (r % 2 == 1);
    const double x = lattice_.x[i];
    const bool at_left = !lattice_.periodic_x && x == row_min[r];
    const bool at_right = !lattice_.periodic_x && x == row_max[r];
    if (!stages_.filtration) continue;  // k = 0: nothing crosses a face either
    double cb = 0;
    const double C = face_conductance(i);
    const double row_scale = impermeable_row(r) ? row_fix : 1.0;
    if (at_left && f.left == FluidFace::drained) {
      if (long_row) e_.reservoir[i] = 1;
      else cb += 2 * C * row_scale;
    }
    if (at_right && f.right == FluidFace::drained) {
      if (long_row) e_.reservoir[i] = 1;
      else cb += 2 * C * row_scale;
    }
    if (r == 0 && f.bottom == FluidFace::drained) cb += 2 * 2 * C;
    if (r == top && f.top == FluidFace::drained) cb += 2 * 2 * C;
    e_.boundary_conductance[i] = cb;
    if (cb > 0) boundary_elements_.push_back(std::uint32_t(i));
    if (e_.reservoir[i]) reservoir_elements_.push_back(std::uint32_t(i));
  }

  for (std::size_t i = 0; i < N; ++i) {
    const auto& pf = laws_of(i).pore;
    const double phi0 = materials_[e_.material[i]].porosity;
    e_.pore_volume[i] = phi0 * e_.volume[i];
    if (e_.reservoir[i]) e_.pore_pressure[i] = e_.pressure_applied[i] = f.boundary_pressure_Pa;
    e_.fluid_mass[i] = pf.mass_at(e_.pore_pressure[i], e_.pore_volume[i]);
    e_.storage[i] = pf.storage(e_.fluid_mass[i], e_.pore_volume[i], e_.volume[i], phi0);
  }
  if (!stages_.filtration) return;

  // Regime shortcut (docs/model.md): filtration much faster than loading is the drained limit.
  filtration_time_s_ = filtration_time_s();
  loading_time_s_ = scene_.loading.loading_time_s;
  if (f.drained_limit_ratio > 0) {
    assert(scene_.loading.rate_driven);  // resolve_scene refuses the shortcut otherwise
    if (filtration_time_ratio() < f.drained_limit_ratio) {
      std::vector<std::uint32_t> all(N);
      for (std::size_t i = 0; i < N; ++i) all[i] = std::uint32_t(i);
      hold_pressure(all, f.boundary_pressure_Pa);
      stages_.filtration = false;
      stages_.drained_limit = true;
      return;
    }
  }

  // explicit stability bound (model.md 6.6, Gershgorin): dt <= storage / (rho sum of conductances)
  conductance_sum_ = e_.boundary_conductance;
  for (std::size_t q = 0; q < P; ++q) {
    conductance_sum_[p_.i[q]] += p_.conductance[q];
    conductance_sum_[p_.j[q]] += p_.conductance[q];
  }
  fluid_dt_bound_ = explicit_bound();
  // sub-steps in floating point: the ratio overflows an int for large k or tiny safety factors
  const double n_needed = std::ceil(dt_ / (f.substep_safety * fluid_dt_bound_));
  std::string mode = f.filtration;
  if (mode == "auto") mode = n_needed > 40 ? "implicit" : "explicit";
  if (mode == "explicit" && !(n_needed <= kMaxExplicitSubsteps))
    throw InputError(SourceLoc{scene_.file, 0, 0}, "fluid.filtration", "\"explicit\"",
                     fmt::format("needs {:.3g} sub-steps per mechanical step (dt = {:.3g} s, explicit "
                                 "bound {:.3g} s x fluid.substep_safety = {})",
                                 n_needed, dt_, fluid_dt_bound_, f.substep_safety),
                     fmt::format("at most {} sub-steps: fluid.filtration = \"implicit\" or \"auto\", "
                                 "a smaller permeability or a larger fluid.substep_safety",
                                 kMaxExplicitSubsteps));
  stages_.implicit_filtration = mode == "implicit";
  stages_.filtration_substeps = stages_.implicit_filtration ? 1 : std::max(1, int(n_needed));
  if (stages_.implicit_filtration) {
    setup_implicit();
  } else {
    lanes_.density_pressure.resize(N);
    lanes_.mass_moved.resize(N);
    lanes_.volume_storage.resize(N);
    lanes_.pair_ij.resize(P);
    for (std::size_t q = 0; q < P; ++q) lanes_.pair_ij[q] = p_.i[q] | std::uint64_t(p_.j[q]) << 32;
  }
}

void Simulation::setup_implicit() {
  const std::size_t N = e_.size(), P = p_.size();
  implicit_ = std::make_shared<ImplicitFiltration>();
  auto& im = *implicit_;
  std::vector<Eigen::Triplet<double>> t;
  for (std::size_t i = 0; i < N; ++i) t.emplace_back(int(i), int(i), 1.0);
  for (std::size_t q = 0; q < P; ++q) {
    t.emplace_back(int(p_.i[q]), int(p_.j[q]), 0.0);
    t.emplace_back(int(p_.j[q]), int(p_.i[q]), 0.0);
  }
  im.A.resize(int(N), int(N));
  im.A.setFromTriplets(t.begin(), t.end());
  im.A.makeCompressed();
  im.diag.resize(N);
  for (std::size_t i = 0; i < N; ++i) im.diag[i] = &im.A.coeffRef(int(i), int(i));
  im.off_ij.resize(P);
  im.off_ji.resize(P);
  for (std::size_t q = 0; q < P; ++q) {
    im.off_ij[q] = &im.A.coeffRef(int(p_.i[q]), int(p_.j[q]));
    im.off_ji[q] = &im.A.coeffRef(int(p_.j[q]), int(p_.i[q]));
  }
  im.rhs.resize(int(N));
  im.x.resize(int(N));
  im.reuse = options_.reuse_factorization;
  im.cg.setTolerance(1e-10);
  im.cg.setMaxIterations(2000);
  im.cg_jacobi.setTolerance(1e-10);
  im.cg_jacobi.setMaxIterations(2000);
}

// Longest drainage path: graph distance (pair hops through permeable pairs) from an element to
// the nearest element that exchanges with a reservoir, plus half a spacing to the face; the time
// is l^2 / D with D = k / (eta S), S = storage / (rho V) per element, its slowest element.
double Simulation::filtration_time_s() const {
  const std::size_t N = e_.size(), P = p_.size();
  std::vector<std::vector<std::uint32_t>> next(N);
  for (std::size_t q = 0; q < P; ++q)
    if (p_.conductance[q] > 0) {
      next[p_.i[q]].push_back(p_.j[q]);
      next[p_.j[q]].push_back(p_.i[q]);
    }
  std::vector<int> hops(N, -1);
  std::vector<std::uint32_t> queue;
  for (std::size_t i = 0; i < N; ++i)
    if (e_.reservoir[i] || e_.boundary_conductance[i] > 0) {
      hops[i] = 0;
      queue.push_back(std::uint32_t(i));
    }
  for (std::size_t h = 0; h < queue.size(); ++h)
    for (const auto j : next[queue[h]])
      if (hops[j] < 0) {
        hops[j] = hops[queue[h]] + 1;
        queue.push_back(j);
      }
  double slowest = 0;  // l^2 eta S / k
  const double eta = scene_.fluid->viscosity_Pa_s;
  for (std::size_t i = 0; i < N; ++i) {
    if (e_.permeability[i] <= 0) continue;
    if (hops[i] < 0) return std::numeric_limits<double>::infinity();  // no path to a drained face
    const double l = (hops[i] + 0.5) * lattice_.d;
    const double rho = e_.fluid_mass[i] / e_.pore_volume[i];
    const double S = e_.storage[i] / (rho * e_.volume[i]);
    slowest = std::max(slowest, l * l * eta * S / e_.permeability[i]);
  }
  return slowest;
}

double Simulation::filtration_time_ratio() const { return filtration_time_s_ / loading_time_s_; }

// explicit stability bound of one element at fluid density rho (model.md 6.6, Gershgorin):
// storage / (rho sum of conductances); none (1e300) for a reservoir or an element without flow
double Simulation::element_dt_bound(std::size_t i, double rho) const {
  if (e_.reservoir[i] || conductance_sum_[i] <= 0) return 1e300;
  return e_.storage[i] / (rho * conductance_sum_[i]);
}

double Simulation::explicit_bound() const {
  double bound = 1e300;
  for (std::size_t i = 0; i < e_.size(); ++i)
    bound = std::min(bound, element_dt_bound(i, e_.fluid_mass[i] / e_.pore_volume[i]));
  return bound;
}

void Simulation::filtration() {
  if (stages_.implicit_filtration) {
    filtration_implicit();
  } else {
    // the explicit bound follows the storage, which shrinks where pores close (a crushed element
    // after failure): re-derive it every step, and take a backward-Euler step instead when it
    // would need more than 8x the set-up sub-steps
    const double bound = pack_filtration_lanes();
    const double n_needed = std::ceil(dt_ / (scene_.fluid->substep_safety * bound));
    if (!(n_needed <= 8.0 * stages_.filtration_substeps)) {
      if (!implicit_) setup_implicit();
      filtration_implicit();
      ++fluid_.implicit_fallback_steps;
    } else {
      filtration_explicit(std::max(int(n_needed), stages_.filtration_substeps));
    }
  }
  hold_reservoirs();
  if (!stages_.mechanics) {
    // rigid skeleton: the pressure follows the mass at fixed pore volume (equation of state)
    for (std::size_t i = 0; i < e_.size(); ++i)
      if (!e_.reservoir[i])
        e_.pore_pressure[i] = e_.pressure_applied[i] =
            std::max(0.0, laws_of(i).pore.pressure(e_.fluid_mass[i], e_.pore_volume[i]));
  }
}

// The explicit sub-steps' workspace from the element columns, and on the same densities the
// stability bound of explicit_bound() (the same value).
double Simulation::pack_filtration_lanes() {
  Lanes2* __restrict rho_p = lanes_.density_pressure.data();
  Lanes2* __restrict m_moved = lanes_.mass_moved.data();
  Lanes2* __restrict v_s = lanes_.volume_storage.data();
  double bound = 1e300;
  for (std::size_t i = 0; i < e_.size(); ++i) {
    const double rho = e_.fluid_mass[i] / e_.pore_volume[i];
    rho_p[i] = Lanes2{rho, e_.pore_pressure[i]};
    m_moved[i] = Lanes2{e_.fluid_mass[i], 0.0};
    v_s[i] = Lanes2{e_.pore_volume[i], e_.storage[i]};
    bound = std::min(bound, element_dt_bound(i, rho));
  }
  return bound;
}

// Explicit sub-steps on the packed workspace (pack_filtration_lanes). Each sub-step moves mass
// with the pressures of the previous one; the pressures used for the fluxes follow the moved mass
// through the fixed-strain storage (feedback of the "stress" rule included, model.md 11.13); the
// element stage of the next step recomputes the pressure exactly from the masses. A pair's flux
// enters the mass and the moved mass of both elements in one lane-wise add.
void Simulation::filtration_explicit(int n) {
  fluid_.max_substeps = std::max<std::int64_t>(fluid_.max_substeps, n);
  const double h = dt_ / n, Pb = scene_.fluid->boundary_pressure_Pa;
  const std::size_t N = e_.size(), P = p_.size();
  Lanes2* __restrict rho_p = lanes_.density_pressure.data();
  Lanes2* __restrict m_moved = lanes_.mass_moved.data();
  const Lanes2* __restrict v_s = lanes_.volume_storage.data();
  const double* __restrict conductance = p_.conductance.data();
  const std::uint64_t* __restrict pair_ij = lanes_.pair_ij.data();
  double inflow = 0;
  for (int s = 0; s < n; ++s) {
    for (std::size_t q = 0; q < P; ++q) {
      const std::uint64_t ij = pair_ij[q];
      const auto i = std::uint32_t(ij), j = std::uint32_t(ij >> 32);
      const Lanes2 a = rho_p[i], b = rho_p[j];
      const double rho = 0.5 * (a[0] + b[0]);
      const double dm = h * rho * conductance[q] * (b[1] - a[1]);
      const Lanes2 both = {dm, dm};
      m_moved[i] += both;
      m_moved[j] -= both;
    }
    for (const auto i : boundary_elements_) {
      const double dm = h * rho_p[i][0] * e_.boundary_conductance[i] * (Pb - rho_p[i][1]);
      m_moved[i] += Lanes2{dm, dm};
      inflow += dm;
    }
    // {m / V_pore, moved / storage}: the next sub-step's density, and the pressure change;
    // reservoirs are held (their pressure, which filtration leaves alone, is put back)
    for (std::size_t i = 0; i < N; ++i) {
      const Lanes2 r = m_moved[i] / v_s[i];
      rho_p[i] = Lanes2{r[0], std::max(0.0, rho_p[i][1] + r[1])};
      m_moved[i] = Lanes2{m_moved[i][0], 0.0};
    }
    for (const auto i : reservoir_elements_) rho_p[i][1] = e_.pore_pressure[i];
  }
  for (std::size_t i = 0; i < N; ++i) {
    e_.fluid_mass[i] = m_moved[i][0];
    e_.pore_pressure[i] = rho_p[i][1];
  }
  fluid_.reservoir_inflow_kg += inflow;
}

// Backward Euler: storage_i (P_i' - P_i) = dt [sum_j rho C_ij (P_j' - P_i') + rho C_b (P_b - P_i')],
// reservoir elements fixed; then the masses move with the new pressures, pairwise.
void Simulation::filtration_implicit() {
  auto& im = *implicit_;
  const std::size_t N = e_.size(), P = p_.size();
  const double dt = dt_, Pb = scene_.fluid->boundary_pressure_Pa;
  for (std::size_t i = 0; i < N; ++i) e_.density[i] = e_.fluid_mass[i] / e_.pore_volume[i];
  for (std::size_t i = 0; i < N; ++i) {
    const double rho = e_.density[i];
    if (e_.reservoir[i]) {
      *im.diag[i] = 1;
      im.rhs[int(i)] = e_.pore_pressure[i];
    } else {
      *im.diag[i] = e_.storage[i] + dt * rho * e_.boundary_conductance[i];
      im.rhs[int(i)] = e_.storage[i] * e_.pore_pressure[i] + dt * rho * e_.boundary_conductance[i] * Pb;
    }
    im.x[int(i)] = e_.pore_pressure[i];
  }
  for (std::size_t q = 0; q < P; ++q) {
    const auto i = p_.i[q], j = p_.j[q];
    const double rho = 0.5 * (e_.density[i] + e_.density[j]);
    const double w = dt * rho * p_.conductance[q];
    const bool ri = e_.reservoir[i], rj = e_.reservoir[j];
    *im.off_ij[q] = (ri || rj) ? 0.0 : -w;
    *im.off_ji[q] = (ri || rj) ? 0.0 : -w;
    if (!ri) {
      *im.diag[i] += w;
      if (rj) im.rhs[int(i)] += w * e_.pore_pressure[j];
    }
    if (!rj) {
      *im.diag[j] += w;
      if (ri) im.rhs[int(j)] += w * e_.pore_pressure[i];
    }
  }
  // solve for the change dP = P' - P (the tolerance then refers to the change, not to P)
  im.rhs -= im.A * im.x;
  auto solve = [&](auto& cg) {
    cg.compute(im.A);
    im.x += cg.solve(im.rhs);
    fluid_.implicit_iterations += cg.iterations();
    if (cg.info() != Eigen::Success || !std::isfinite(cg.error())) ++fluid_.implicit_unconverged_steps;
  };
  if (im.reuse) {
    solve(im.cg);
    fluid_.implicit_factorizations = im.cg.preconditioner().factorizations;
  } else {
    solve(im.cg_jacobi);
  }
  double inflow = 0;
  for (std::size_t q = 0; q < P; ++q) {
    const auto i = p_.i[q], j = p_.j[q];
    const double rho = 0.5 * (e_.density[i] + e_.density[j]);  // the densities of the step start
    const double dm = dt * rho * p_.conductance[q] * (im.x[int(j)] - im.x[int(i)]);
    e_.fluid_mass[i] += dm;
    e_.fluid_mass[j] -= dm;
  }
  for (const auto i : boundary_elements_) {
    const double dm = dt * e_.density[i] * e_.boundary_conductance[i] * (Pb - im.x[int(i)]);
    e_.fluid_mass[i] += dm;
    inflow += dm;
  }
  for (std::size_t i = 0; i < N; ++i)
    if (!e_.reservoir[i]) e_.pore_pressure[i] = std::max(0.0, im.x[int(i)]);
  fluid_.reservoir_inflow_kg += inflow;
}

// Elements held at the reservoir pressure exchange whatever mass that takes with the reservoir.
void Simulation::hold_reservoirs() {
  for (const auto i : reservoir_elements_) {
    const double Pb = e_.hold_pressure[i];
    const double m = laws_of(i).pore.mass_at(Pb, e_.pore_volume[i]);
    fluid_.reservoir_inflow_kg += m - e_.fluid_mass[i];
    e_.fluid_mass[i] = m;
    e_.pore_pressure[i] = Pb;
  }
}

void Simulation::hold_pressure(const std::vector<std::uint32_t>& elements, double P_Pa) {
  assert(stages_.fluid);
  for (const auto i : elements) {
    if (!e_.reservoir[i]) reservoir_elements_.push_back(i);
    e_.reservoir[i] = 1;
    e_.hold_pressure[i] = P_Pa;
    e_.pore_pressure[i] = e_.pressure_applied[i] = P_Pa;
    const double m = laws_of(i).pore.mass_at(P_Pa, e_.pore_volume[i]);
    fluid_.reservoir_inflow_kg += m - e_.fluid_mass[i];
    e_.fluid_mass[i] = m;
  }
}

}  // namespace hca
