// The stages of a time step: one loop each over elements or pairs, over the columns they touch.
// Laws come from engine/laws/; nothing here allocates, and no stage branches on a module per pair.
#include <cassert>
#include <cmath>

#include "engine/laws/coulomb_contact.hpp"
#include "engine/laws/drucker_prager.hpp"
#include "engine/laws/nikolaevskiy.hpp"
#include "engine/laws/plane_closure.hpp"
#include "engine/laws/pore_fluid.hpp"
#include "engine/simulation.hpp"

namespace hca {

// Leapfrog kick and drift. Platen rows: y-velocity prescribed (and x held if bonded); the force
// the platen must exert to impose that motion is their reaction, which enters their Love stress.
void Simulation::kick_drift() {
  const double dt = dt_;
  const double t_half = time_ + 0.5 * dt;
  const bool presc_bottom = stages_.platens && bool(bottom_velocity);
  const bool presc_top = stages_.platens && bool(top_velocity) && !top_traction;
  const bool traction_top = stages_.platens && bool(top_traction);
  const double f_top = traction_top ? top_traction(time_) * lattice_.load_width() /
                                          double(top_row_.size())
                                    : 0.0;
  double top_vy_sum = 0;
  const double v_bottom = presc_bottom ? bottom_velocity(t_half) : 0.0;
  const double v_top = presc_top ? top_velocity(t_half) : 0.0;
  const bool bonded = scene_.loading.bonded_platens;
  const double alpha = stages_.local_damping ? scene_.numerics.damping_ratio : 0.0;
  double top_sum = 0, bottom_sum = 0, ext_power = 0;

  const std::size_t N = e_.size();
  for (std::size_t i = 0; i < N; ++i) {
    double fx = e_.force[i].fx, fy = e_.force[i].fy, tq = e_.force[i].torque;
    if (alpha > 0) {  // Cundall local damping: F -= alpha |F| sign(v)
      auto sign = [](double v) { return v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0); };
      fx -= alpha * std::abs(fx) * sign(e_.vx[i]);
      fy -= alpha * std::abs(fy) * sign(e_.vy[i]);
      tq -= alpha * std::abs(tq) * sign(e_.omega[i]);
    }
    const double m = e_.mass[i];
    const double vy_old = e_.vy[i];
    const auto role = Role(e_.role[i]);
    if (traction_top && role == Role::top_platen) {  // the load acts on the row's top faces
      fy += f_top;
      e_.platen_fy[i] = f_top;
      top_sum += f_top;
    }
    const bool presc = (role == Role::top_platen && presc_top) ||
                       (role == Role::bottom_platen && presc_bottom);
    if (!presc) {
      e_.vx[i] += fx / m * dt;
      e_.vy[i] += fy / m * dt;
    } else {
      const double vy_new = role == Role::top_platen ? v_top : v_bottom;
      const double ry = m * (vy_new - e_.vy[i]) / dt - fy;
      double rx = 0, vx_new = e_.vx[i] + fx / m * dt;
      if (bonded) {
        vx_new = 0;
        rx = m * (0 - e_.vx[i]) / dt - fx;
      }
      ext_power += ry * 0.5 * (vy_new + e_.vy[i]) + rx * 0.5 * (vx_new + e_.vx[i]);
      e_.platen_fx[i] = rx;
      e_.platen_fy[i] = ry;
      (role == Role::top_platen ? top_sum : bottom_sum) += ry;
      e_.vx[i] = vx_new;
      e_.vy[i] = vy_new;
    }
    if (traction_top && role == Role::top_platen) {
      top_vy_sum += e_.vy[i];
      ext_power += f_top * 0.5 * (vy_old + e_.vy[i]);
    }
    e_.omega[i] += tq / e_.inertia[i] * dt;
    e_.x[i] += e_.vx[i] * dt;
    e_.y[i] += e_.vy[i] * dt;
    e_.theta[i] += e_.omega[i] * dt;
    e_.force[i] = ForceSums{};
    e_.lsq[i] = LeastSquaresSums{};
  }
  if (presc_top) {
    top_reaction_ = top_sum;
    top_displacement_ += v_top * dt;
  }
  if (traction_top) {
    top_reaction_ = top_sum;
    top_displacement_ += top_vy_sum / double(top_row_.size()) * dt;
  }
  if (presc_bottom) {
    bottom_reaction_ = bottom_sum;
    bottom_displacement_ += v_bottom * dt;
  }
  energy_.external_work += ext_power * dt;
}

// Relative displacement of each pair over the step, split into the centre-distance change d_r
// and the shear displacement d_l at the contact point (rotations included, model.md 3.1), and the
// least-squares sums of each element: A = sum du (x) r, B = sum r (x) r over linked pairs and
// unlinked pairs in contact.
void Simulation::pair_increments() {
  const double dt = dt_;
  const std::size_t P = p_.size();
  for (std::size_t k = 0; k < P; ++k) {
    const auto i = p_.i[k], j = p_.j[k];
    const double dux = (e_.vx[j] - e_.vx[i]) * dt, duy = (e_.vy[j] - e_.vy[i]) * dt;
    const double nx = p_.nx[k], ny = p_.ny[k], r = p_.r[k];
    const double dn = dux * nx + duy * ny;
    const double dl = -dux * ny + duy * nx - (e_.omega[i] + e_.omega[j]) * 0.5 * r * dt;
    p_.dr_r[k] = dn / r;
    p_.dl_r[k] = dl / r;
    if (!p_.contact[k]) continue;
    const double rx = r * nx, ry = r * ny;
    const double axx = dux * rx, axy = dux * ry, ayx = duy * rx, ayy = duy * ry;
    const double bxx = rx * rx, bxy = rx * ry, byy = ry * ry;
    for (const auto e : {i, j}) {
      auto& l = e_.lsq[e];
      l.a_xx += axx;
      l.a_xy += axy;
      l.a_yx += ayx;
      l.a_yy += ayy;
      l.b_xx += bxx;
      l.b_xy += bxy;
      l.b_yy += byy;
    }
  }
}

// Element strain increment by least squares, d eps = A B^-1 (exact for affine motion), and the
// many-body drive D from Hooke's law with the plane closure (model.md 11.1). With pore fluid the
// element's pressure change dP at fixed fluid mass is solved together with its mean stress and
// pore volume (laws/pore_fluid.hpp); it also carries the mass that filtration moved since.
template <bool PlaneStrain, bool Fluid>
void Simulation::element_strain_impl() {
  const Material& mat = materials_[0];
  const law::PlaneStrainClosure strain_closure(mat);
  const law::PlaneStressClosure stress_closure(mat);
  const double c = mat.many_body_c;
  law::PoreFluidElement pf{};
  std::int64_t floored = 0;
  if constexpr (Fluid) pf = pore_fluid_law();
  const std::size_t N = e_.size();
  for (std::size_t i = 0; i < N; ++i) {
    const auto& l = e_.lsq[i];
    const double bxx = l.b_xx, bxy = l.b_xy, byy = l.b_yy;
    const double det = bxx * byy - bxy * bxy;
    double tr2 = 0;
    if (det > 0.05 * (bxx + byy) * (bxx + byy)) {  // well posed: not (nearly) collinear pairs
      // (A B^-1)_xx + (A B^-1)_yy with B^-1 = [byy -bxy; -bxy bxx] / det
      tr2 = (l.a_xx * byy - l.a_xy * bxy - l.a_yx * bxy + l.a_yy * bxx) / det;
    }
    double dm = PlaneStrain ? strain_closure.d_mean(tr2) : stress_closure.d_mean(tr2);
    double drive = c * dm;
    if constexpr (Fluid) {
      const double V = e_.volume[i];
      const double phi = e_.pore_volume[i] / V;
      double dP = 0;
      if (e_.reservoir[i]) {  // held at the reservoir pressure: its mass follows
        e_.pore_volume[i] += pf.dv_pore(V, phi, tr2, 0.0);
        const double m_held = pf.mass_at(e_.pressure_applied[i], e_.pore_volume[i]);
        fluid_.reservoir_inflow_kg += m_held - e_.fluid_mass[i];
        e_.fluid_mass[i] = m_held;
      } else {
        const double B = pf.dv_dP(e_.fluid_mass[i], e_.pore_volume[i], V, phi);
        const auto u = pf.solve(e_.fluid_mass[i], e_.pore_volume[i], V, phi, tr2,
                                e_.pressure_applied[i], B);
        e_.storage[i] = pf.storage_with(e_.fluid_mass[i], u.v_pore, B);
        dP = u.dP;
        e_.pore_volume[i] = u.v_pore;
        e_.floored[i] = std::uint8_t(u.floored);
        floored += std::int64_t(u.floored);
        if (u.floored && fluid_.first_floor_time_s < 0) {
          fluid_.first_floor_time_s = time_;
          fluid_.first_floor_x_m = e_.x[i];
          fluid_.first_floor_y_m = e_.y[i];
        }
      }
      e_.pressure_applied[i] += dP;
      e_.pore_pressure[i] = e_.pressure_applied[i];
      dm = pf.d_mean(tr2, dP);
      drive = pf.drive(c, dm, dP);
    }
    e_.dsigma_mean[i] = drive;
    if constexpr (PlaneStrain) e_.szz[i] += drive;  // d sigma_zz = D (eps_zz = 0)
    e_.love[i] = LoveSums{};
  }
  if constexpr (Fluid) {
    fluid_.floored_elements = floored;
    fluid_.ever_floored += floored;
  }
}
template void Simulation::element_strain_impl<true, true>();
template void Simulation::element_strain_impl<true, false>();
template void Simulation::element_strain_impl<false, true>();
template void Simulation::element_strain_impl<false, false>();

// Many-body pair law (laws/pair_elastic.hpp); unlinked pairs keep compression only, with Coulomb
// friction; the pair's share of the Love average q S (sigma n n + tau n t) / V goes to both
// elements (equal q, so the same share).
// a (P - P0) of a pair's mean pore pressure: the Biot part of its normal stress (0 when dry)
double Simulation::pair_biot_pressure(std::uint32_t i, std::uint32_t j) const {
  if (!stages_.fluid) return 0.0;
  return materials_[0].biot_a *
         (0.5 * (e_.pore_pressure[i] + e_.pore_pressure[j]) - scene_.fluid->initial_pressure_Pa);
}

void Simulation::pair_stress() {
  if (stages_.uniform_pairs) pair_stress_impl<true>();
  else pair_stress_impl<false>();
}

template <bool Uniform>
void Simulation::pair_stress_impl() {
  const std::size_t P = p_.size();
  const PairConstants u = uniform_;
  double work = 0;
  for (std::size_t k = 0; k < P; ++k) {
    const auto i = p_.i[k], j = p_.j[k];
    const double stiffness = Uniform ? u.stiffness : p_.stiffness[k];
    const double mb_i = Uniform ? u.mb_i : p_.mb_i[k], mb_j = Uniform ? u.mb_j : p_.mb_j[k];
    const double s0 = p_.sigma[k], t0 = p_.tau[k];
    const double dr_r = p_.dr_r[k], dl_r = p_.dl_r[k];
    double s = s0 + stiffness * dr_r + mb_i * e_.dsigma_mean[i] +
               mb_j * e_.dsigma_mean[j];  // drives D_i, D_j of element_strain
    double t = t0 + stiffness * dl_r;
    if (!p_.linked[k]) {
      const double aP = pair_biot_pressure(i, j);
      law::CoulombContact{p_.friction[k]}.limit(s, t, aP);
      p_.contact[k] = (s + aP < 0) ? 1 : 0;
    }
    p_.sigma[k] = s;
    p_.tau[k] = t;
    const double area = Uniform ? u.area : p_.area[k];
    work += area * p_.r[k] * (0.5 * (s0 + s) * dr_r + 0.5 * (t0 + t) * dl_r);
    const double nx = p_.nx[k], ny = p_.ny[k], w = Uniform ? u.love_weight : p_.love_weight[k];
    const double cxx = w * (s * nx * nx - t * nx * ny);
    const double cyy = w * (s * ny * ny + t * nx * ny);
    const double cxy = w * (s * nx * ny + 0.5 * t * (nx * nx - ny * ny));
    auto& li = e_.love[i];
    auto& lj = e_.love[j];
    li.xx += cxx;
    li.yy += cyy;
    li.xy += cxy;
    lj.xx += cxx;
    lj.yy += cyy;
    lj.xy += cxy;
  }
  energy_.internal_work += work;
}

// Love stress of the platen rows includes the platen reaction acting at the arm sqrt(3) d / 4
// (model.md 11.4): sigma_ab += arm_a F_b / V, symmetrised.
void Simulation::love_stress() {
  const std::size_t N = e_.size();
  for (std::size_t i = 0; i < N; ++i) {
    e_.sxx[i] = e_.love[i].xx;
    e_.syy[i] = e_.love[i].yy;
    e_.sxy[i] = e_.love[i].xy;
  }
  if (!stages_.platens) return;
  for (const auto* row : {&top_row_, &bottom_row_}) {
    const double arm = row == &top_row_ ? platen_arm_ : -platen_arm_;
    for (const auto i : *row) {
      e_.syy[i] += arm * e_.platen_fy[i] / e_.volume[i];
      e_.sxy[i] += 0.5 * arm * e_.platen_fx[i] / e_.volume[i];
    }
  }
}

// Radial return of plastic elements (laws/nikolaevskiy.hpp), then every pair of a plastic element
// takes the q-weighted (here: arithmetic) mean of the two elements' scaled values (Newton 3,
// model.md 4.4).
void Simulation::plasticity() {
  const Material& m = materials_[0];
  const law::Nikolaevskiy rule{m.shear_modulus_Pa, m.bulk_modulus_Pa, m.internal_friction,
                               m.dilatancy, m.yield_stress_Pa};
  const bool strain = stages_.plane_strain, fluid = stages_.fluid;
  const double b = m.pore_pressure_factor, P0 = fluid ? scene_.fluid->initial_pressure_Pa : 0.0;
  for (const auto i : plastic_elements_) {
    const double szz = strain ? e_.szz[i] : 0.0;
    const auto inv = law::StressInvariants::of(e_.sxx[i], e_.syy[i], szz, e_.sxy[i]);
    const double tau = inv.eq_Pa / std::sqrt(3.0);
    const double bP = fluid ? b * (e_.pore_pressure[i] - P0) : 0.0;
    const auto r = strain ? rule.plane_strain(inv.mean_Pa, tau, bP)
                          : rule.plane_stress(inv.mean_Pa, tau, bP);
    e_.ret_m[i] = r.M;
    e_.ret_mean_tr[i] = inv.mean_Pa;
    e_.ret_mean_fin[i] = r.mean_fin_Pa;
    if (!r.yielded) continue;
    const double mt = inv.mean_Pa, mf = r.mean_fin_Pa, M = r.M;
    e_.sxx[i] = (e_.sxx[i] - mt) * M + mf;
    e_.syy[i] = (e_.syy[i] - mt) * M + mf;
    e_.sxy[i] *= M;
    if (strain) e_.szz[i] = (e_.szz[i] - mt) * M + mf;
    e_.gamma_p[i] += r.d_gamma_p;
    e_.theta_p[i] += r.d_theta_p;
    if (fluid) e_.pore_volume[i] += e_.volume[i] * r.d_theta_p;  // dilatancy opens pores
  }
  for (const auto k : plastic_pairs_) {
    const auto i = p_.i[k], j = p_.j[k];
    const double s = p_.sigma[k];
    const double si = (s - e_.ret_mean_tr[i]) * e_.ret_m[i] + e_.ret_mean_fin[i];
    const double sj = (s - e_.ret_mean_tr[j]) * e_.ret_m[j] + e_.ret_mean_fin[j];
    p_.sigma[k] = 0.5 * (si + sj);
    p_.tau[k] *= 0.5 * (e_.ret_m[i] + e_.ret_m[j]);
  }
  for (const auto i : plastic_elements_) {
    e_.ret_m[i] = 1;
    e_.ret_mean_tr[i] = e_.ret_mean_fin[i] = 0;
  }
}

// Drucker-Prager per linked pair on the stress interpolated to the contact point (equal q: the
// mean of the two element tensors); a broken pair keeps only compression and friction.
void Simulation::fracture() {
  const bool strain = stages_.plane_strain, fluid = stages_.fluid;
  const double b = materials_[0].pore_pressure_factor;
  const double P0 = fluid ? scene_.fluid->initial_pressure_Pa : 0.0;
  // sigma_DP is convex in (stress, P), so a pair's value on the mean of its two elements' states
  // is at most the larger of the elements' own values: pairs of two elements below the pair's
  // strength cannot break and are skipped after one comparison (one material: one lambda)
  assert(materials_.size() == 1);
  const law::DruckerPrager element_dp{materials_[0].strength_ratio};
  const std::size_t N = e_.size(), P = p_.size();
  for (std::size_t i = 0; i < N; ++i) {
    const auto inv = law::StressInvariants::of(e_.sxx[i], e_.syy[i], strain ? e_.szz[i] : 0.0,
                                               e_.sxy[i]);
    const double bP = fluid ? b * (e_.pore_pressure[i] - P0) : 0.0;
    e_.dp_stress[i] = element_dp.equivalent(inv.mean_Pa, inv.eq_Pa, bP);
  }
  for (std::size_t k = 0; k < P; ++k) {
    if (!p_.linked[k] || !p_.breakable[k]) continue;
    const auto i = p_.i[k], j = p_.j[k];
    if (std::max(e_.dp_stress[i], e_.dp_stress[j]) < (1 - 1e-12) * p_.strength[k]) continue;
    const double szz = strain ? 0.5 * (e_.szz[i] + e_.szz[j]) : 0.0;
    const auto inv = law::StressInvariants::of(0.5 * (e_.sxx[i] + e_.sxx[j]),
                                               0.5 * (e_.syy[i] + e_.syy[j]), szz,
                                               0.5 * (e_.sxy[i] + e_.sxy[j]));
    const double bP =
        fluid ? b * (0.5 * (e_.pore_pressure[i] + e_.pore_pressure[j]) - P0) : 0.0;
    const double dp =
        law::DruckerPrager{p_.strength_ratio[k]}.equivalent(inv.mean_Pa, inv.eq_Pa, bP);
    if (dp >= p_.strength[k]) {
      p_.linked[k] = 0;
      ++broken_;
      const double aP = pair_biot_pressure(i, j);
      law::CoulombContact{p_.friction[k]}.limit(p_.sigma[k], p_.tau[k], aP);
      p_.contact[k] = (p_.sigma[k] + aP < 0) ? 1 : 0;
    }
  }
}

// Geometry at the new positions, then the pair forces F = S (sigma n + tau t) (+ viscous pair
// damping on the relative velocity), equal and opposite on i and j, and torques q S tau on both.
void Simulation::pair_forces() {
  if (stages_.uniform_pairs) pair_forces_impl<true>();
  else pair_forces_impl<false>();
}

template <bool Uniform>
void Simulation::pair_forces_impl() {
  const PairConstants u = uniform_;
  const bool damp = stages_.pair_damping;
  const double inv_dt = dt_ > 0 ? 1.0 / dt_ : 0.0;
  const std::size_t P = p_.size();
  double dissipated = 0;
  for (std::size_t k = 0; k < P; ++k) {
    const auto i = p_.i[k], j = p_.j[k];
    const double dx = e_.x[j] + p_.shift_x[k] - e_.x[i], dy = e_.y[j] - e_.y[i];
    const double r = std::sqrt(dx * dx + dy * dy);
    const double inv_r = 1.0 / r;
    const double nx = dx * inv_r, ny = dy * inv_r;
    const double r_old = p_.r[k];
    p_.nx[k] = nx;
    p_.ny[k] = ny;
    p_.r[k] = r;
    const double S = Uniform ? u.area : p_.area[k];
    double fn = S * p_.sigma[k], ft = S * p_.tau[k];
    if (damp && p_.contact[k]) {
      // the pair's relative velocity over this step, normal and tangential (rotations included),
      // is what pair_increments measured: d_r/dt, d_l/dt with the velocities of this step
      const double vn = p_.dr_r[k] * r_old * inv_dt, vt = p_.dl_r[k] * r_old * inv_dt;
      const double c = Uniform ? u.damping : p_.damping[k];
      fn += c * vn;
      ft += c * vt;
      dissipated += c * (vn * vn + vt * vt);
    }
    const double fx = fn * nx - ft * ny, fy = fn * ny + ft * nx;
    const double tq = 0.5 * r * ft;
    auto& fi = e_.force[i];
    auto& fj = e_.force[j];
    fi.fx += fx;
    fi.fy += fy;
    fi.torque += tq;
    fj.fx -= fx;
    fj.fy -= fy;
    fj.torque += tq;
  }
  energy_.damping_work += dissipated * dt_;
}

}  // namespace hca
