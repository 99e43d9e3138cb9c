// The stages of a time step: one loop each over elements or pairs, over the columns they touch.
// Laws come from engine/laws/; nothing here allocates, and no stage branches on a module per pair.
#include <algorithm>
#include <cassert>
#include <cmath>

#include "engine/laws/coulomb_contact.hpp"
#include "engine/laws/drucker_prager.hpp"
#include "engine/laws/pair_elastic.hpp"
#include "engine/laws/nikolaevskiy.hpp"
#include "engine/laws/plane_closure.hpp"
#include "engine/laws/pore_fluid.hpp"
#include "engine/simulation.hpp"

namespace hca {

// Leapfrog kick and drift. Elements of a boundary group follow its drive per direction
// (engine/boundary.hpp): a prescribed or servo velocity, whose reaction (the force the boundary
// exerts to impose it) enters their Love stress, a traction, or free motion.
void Simulation::kick_drift() {
  if (stages_.uniform_materials) kick_drift_impl<true>();
  else kick_drift_impl<false>();
}

// Uniform: one material, so every element has the same mass and rotational inertia (read once).
template <bool Uniform>
void Simulation::kick_drift_impl() {
  assert(!Uniform || materials_.size() == 1);
  const double mass_uniform = e_.mass.empty() ? 0.0 : e_.mass[0];
  const double inertia_uniform = e_.inertia.empty() ? 0.0 : e_.inertia[0];
  const double dt = dt_;
  const double t_half = time_ + 0.5 * dt;
  const double alpha = stages_.local_damping ? scene_.numerics.damping_ratio : 0.0;
  double ext_power = 0;

  // each group's drive of this step, once
  for (std::size_t g = 0; g < groups_.size(); ++g) {
    const BoundaryGroup& G = groups_[g];
    GroupStep& s = group_step_[g];
    s = GroupStep{};
    const double n = double(G.elements.size());
    auto axis = [&](const AxisDrive& d, double& v, double& f_each, bool y) {
      switch (d.kind) {
        case DriveKind::velocity: v = d.of_time(t_half); break;
        case DriveKind::traction: f_each = d.of_time(time_) * G.load_width_m / n; break;
        case DriveKind::servo: {
          // v = G (q w + F_sample), F_sample = the sample's pair forces on the group (last step)
          double f_sample = 0;
          for (const auto i : G.elements) f_sample += y ? e_.force[i].fy : e_.force[i].fx;
          v = G.servo_gain_m_s_N * (d.of_time(time_) * G.load_width_m + f_sample);
          break;
        }
        case DriveKind::free: break;
      }
    };
    axis(G.x, s.vx, s.fx_each, false);
    axis(G.y, s.vy, s.fy_each, true);
  }
  // one direction of one element of a group: returns the drive's power
  auto drive = [dt](DriveKind kind, double v_drive, double f_each, double m, double f, double& v,
                    double& boundary_f, double& reaction, double& v_sum) {
    double power = 0;
    switch (kind) {
      case DriveKind::free:
        v += f / m * dt;
        boundary_f = 0;
        break;
      case DriveKind::traction: {
        const double v_old = v;
        v += (f + f_each) / m * dt;
        boundary_f = f_each;
        reaction += f_each;
        power = f_each * 0.5 * (v_old + v);
        break;
      }
      case DriveKind::velocity:
      case DriveKind::servo: {
        const double r = m * (v_drive - v) / dt - f;
        power = r * 0.5 * (v_drive + v);
        boundary_f = r;
        reaction += r;
        v = v_drive;
        break;
      }
    }
    v_sum += v;
    return power;
  };

  const std::size_t N = e_.size();
  for (std::size_t i = 0; i < N; ++i) {
    double fx = e_.force[i].fx, fy = e_.force[i].fy, tq = e_.force[i].torque;
    if (alpha > 0) {  // Cundall local damping: F -= alpha |F| sign(v)
      auto sign = [](double v) { return v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0); };
      fx -= alpha * std::abs(fx) * sign(e_.vx[i]);
      fy -= alpha * std::abs(fy) * sign(e_.vy[i]);
      tq -= alpha * std::abs(tq) * sign(e_.omega[i]);
    }
    const double m = Uniform ? mass_uniform : e_.mass[i];
    const auto g = e_.group[i];
    if (g == kNoGroup) {
      e_.vx[i] += fx / m * dt;
      e_.vy[i] += fy / m * dt;
    } else {
      const BoundaryGroup& G = groups_[g];
      GroupStep& s = group_step_[g];
      ext_power += drive(G.y.kind, s.vy, s.fy_each, m, fy, e_.vy[i], e_.boundary_fy[i], s.ry, s.sum_vy);
      ext_power += drive(G.x.kind, s.vx, s.fx_each, m, fx, e_.vx[i], e_.boundary_fx[i], s.rx, s.sum_vx);
    }
    e_.omega[i] += tq / (Uniform ? inertia_uniform : e_.inertia[i]) * dt;
    e_.x[i] += e_.vx[i] * dt;
    e_.y[i] += e_.vy[i] * dt;
    e_.force[i] = ForceSums{};
  }
  // each group's reactions, displacements and work
  for (std::size_t g = 0; g < groups_.size(); ++g) {
    BoundaryGroup& G = groups_[g];
    const GroupStep& s = group_step_[g];
    const double n = double(G.elements.size());
    auto advance = [&](const AxisDrive& d, double v, double r, double v_sum, double& reaction,
                       double& displacement, double& velocity) {
      const bool moved_as_one = d.kind == DriveKind::velocity || d.kind == DriveKind::servo;
      reaction = r;
      velocity = moved_as_one ? v : v_sum / n;
      displacement += velocity * dt;
    };
    advance(G.x, s.vx, s.rx, s.sum_vx, G.reaction_x_N, G.displacement_x_m, G.velocity_x_m_s);
    advance(G.y, s.vy, s.ry, s.sum_vy, G.reaction_y_N, G.displacement_y_m, G.velocity_y_m_s);
    G.work_x_J += G.reaction_x_N * G.velocity_x_m_s * dt;
    G.work_y_J += G.reaction_y_N * G.velocity_y_m_s * dt;
  }
  energy_.external_work += ext_power * dt;
}
template void Simulation::kick_drift_impl<true>();
template void Simulation::kick_drift_impl<false>();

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
template <bool PlaneStrain, bool Fluid, bool Uniform>
void Simulation::element_strain_impl() {
  // the uniform path (one material, StageList::uniform_materials) reads its laws once
  assert(!Uniform || materials_.size() == 1);
  const ElementLaws uniform = laws_.front();
  std::int64_t floored = 0, no_root = 0;
  const std::size_t N = e_.size();
  for (std::size_t i = 0; i < N; ++i) {
    const ElementLaws& L = Uniform ? uniform : laws_of(i);
    const double c = L.many_body_c;
    const LeastSquaresSums l = e_.lsq[i];
    e_.lsq[i] = LeastSquaresSums{};  // read: the next step's pairs sum from zero
    const double bxx = l.b_xx, bxy = l.b_xy, byy = l.b_yy;
    const double det = bxx * byy - bxy * bxy;
    double tr2 = 0;
    if (det > 0.05 * (bxx + byy) * (bxx + byy)) {  // well posed: not (nearly) collinear pairs
      // (A B^-1)_xx + (A B^-1)_yy with B^-1 = [byy -bxy; -bxy bxx] / det
      tr2 = (l.a_xx * byy - l.a_xy * bxy - l.a_yx * bxy + l.a_yy * bxx) / det;
    }
    double dm = PlaneStrain ? L.strain_closure.d_mean(tr2) : L.stress_closure.d_mean(tr2);
    double drive = c * dm;
    if constexpr (Fluid) {
      const law::PoreFluidElement& pf = L.pore;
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
        no_root += std::int64_t(u.no_root);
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
    e_.sxx[i] = e_.syy[i] = e_.sxy[i] = 0;  // pair_stress sums the Love average into them
  }
  if constexpr (Fluid) {
    fluid_.floored_elements = floored;
    fluid_.ever_floored += floored;
    fluid_.pressure_no_root += no_root;
  }
}
template void Simulation::element_strain_impl<true, true, true>();
template void Simulation::element_strain_impl<true, false, true>();
template void Simulation::element_strain_impl<false, true, true>();
template void Simulation::element_strain_impl<false, false, true>();
template void Simulation::element_strain_impl<true, true, false>();
template void Simulation::element_strain_impl<true, false, false>();
template void Simulation::element_strain_impl<false, true, false>();
template void Simulation::element_strain_impl<false, false, false>();

// Many-body pair law (laws/pair_elastic.hpp); unlinked pairs keep compression only, with Coulomb
// friction; the pair's share of the Love average q S (sigma n n + tau n t) / V goes to both
// elements (equal q, so the same share).
// a (P - P0) of a pair's mean pore pressure: the Biot part of its normal stress (0 when dry);
// the pair's a is the mean of its elements' (exactly a for one material)
double Simulation::pair_biot_pressure(std::uint32_t i, std::uint32_t j) const {
  if (!stages_.fluid) return 0.0;
  const double a = 0.5 * (laws_of(i).biot_a + laws_of(j).biot_a);
  return a * (0.5 * (e_.pore_pressure[i] + e_.pore_pressure[j]) - scene_.fluid->initial_pressure_Pa);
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
    const law::PairElastic law = Uniform ? law::PairElastic{u.stiffness, u.mb_i, u.mb_j}
                                         : law::PairElastic{p_.stiffness[k], p_.mb_i[k], p_.mb_j[k]};
    const double s0 = p_.sigma[k], t0 = p_.tau[k];
    const double dr_r = p_.dr_r[k], dl_r = p_.dl_r[k];
    // drives D_i, D_j of element_strain
    double s = law.sigma_after(s0, dr_r, e_.dsigma_mean[i], e_.dsigma_mean[j]);
    double t = law.tau_after(t0, dl_r);
    if (!p_.linked[k]) {
      const double aP = pair_biot_pressure(i, j);
      const auto rule = law::PostFailure(p_.post_failure[k]);
      p_.contact[k] = law::CoulombContact{p_.friction[k]}.apply(rule, s, t, aP) ? 1 : 0;
    }
    p_.sigma[k] = s;
    p_.tau[k] = t;
    const double area = Uniform ? u.area : p_.area[k];
    work += area * p_.r[k] * (0.5 * (s0 + s) * dr_r + 0.5 * (t0 + t) * dl_r);
    const double nx = p_.nx[k], ny = p_.ny[k], w = Uniform ? u.love_weight : p_.love_weight[k];
    const double cxx = w * (s * nx * nx - t * nx * ny);
    const double cyy = w * (s * ny * ny + t * nx * ny);
    const double cxy = w * (s * nx * ny + 0.5 * t * (nx * nx - ny * ny));
    e_.sxx[i] += cxx;
    e_.syy[i] += cyy;
    e_.sxy[i] += cxy;
    e_.sxx[j] += cxx;
    e_.syy[j] += cyy;
    e_.sxy[j] += cxy;
  }
  energy_.internal_work += work;
}

// Love stress of a boundary group's elements includes the boundary reaction acting at the arm sqrt(3) d / 4
// (model.md 11.4): sigma_ab += arm_a F_b / V, symmetrised.
void Simulation::love_stress() {
  // the pairs' shares are summed by pair_stress; what is left is the boundary reactions'
  if (!stages_.boundary_groups) return;
  for (const auto& g : groups_) {
    const double arm = g.love_arm_m;
    if (arm == 0) continue;
    for (const auto i : g.elements) {
      e_.syy[i] += arm * e_.boundary_fy[i] / e_.volume[i];
      e_.sxy[i] += 0.5 * arm * e_.boundary_fx[i] / e_.volume[i];
    }
  }
}

// Radial return of plastic elements (laws/nikolaevskiy.hpp), then every pair of a plastic element
// takes the q-weighted (here: arithmetic) mean of the two elements' scaled values (Newton 3,
// model.md 4.4).
void Simulation::plasticity() {
  if (stages_.uniform_materials) plasticity_impl<true>();
  else plasticity_impl<false>();
}

template <bool Uniform>
void Simulation::plasticity_impl() {
  const ElementLaws uniform = laws_[0];
  const bool strain = stages_.plane_strain, fluid = stages_.fluid;
  const double P0 = fluid ? scene_.fluid->initial_pressure_Pa : 0.0;
  for (const auto i : plastic_elements_) {
    const ElementLaws& L = Uniform ? uniform : laws_of(i);
    const law::Nikolaevskiy& rule = L.plastic;
    const double b = L.pore_pressure_factor;
    const double szz = strain ? e_.szz[i] : 0.0;
    const auto inv = law::StressInvariants::of(e_.sxx[i], e_.syy[i], szz, e_.sxy[i]);
    const double tau = inv.eq_Pa / std::sqrt(3.0);
    const double bP = fluid ? b * (e_.pore_pressure[i] - P0) : 0.0;
    const auto r = strain ? rule.plane_strain(inv.mean_Pa, tau, bP, e_.gamma_p[i])
                          : rule.plane_stress(inv.mean_Pa, tau, bP, e_.gamma_p[i]);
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
    if (fluid) {  // the pore-volume rule on the returned state, and the dilatancy
      const double dv = L.pore.dv_pore_return(e_.volume[i], mf - mt, r.d_theta_p);
      e_.pore_volume[i] = std::max(law::PoreFluidElement::v_pore_min(e_.volume[i]),
                                   e_.pore_volume[i] + dv);
    }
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
template void Simulation::plasticity_impl<true>();
template void Simulation::plasticity_impl<false>();

// Drucker-Prager per linked pair on the stress interpolated to the contact point (equal q: the
// mean of the two element tensors); a broken pair keeps only compression and friction.
void Simulation::fracture() {
  if (stages_.uniform_materials) fracture_impl<true>();
  else fracture_impl<false>();
}

template <bool Uniform>
void Simulation::fracture_impl() {
  const ElementLaws uniform = laws_[0];
  const bool strain = stages_.plane_strain, fluid = stages_.fluid;
  const double P0 = fluid ? scene_.fluid->initial_pressure_Pa : 0.0;
  // sigma_DP is convex in (stress, P), so a pair's value on the mean of its two elements' states
  // is at most the larger of the elements' own values when both have the pair's lambda and b (one
  // material): such pairs of two elements below the pair's strength cannot break and are skipped
  // after one comparison; pairs between two materials are always evaluated
  // With one material the same bound holds for the whole sample: while every element is below
  // the weakest breakable pair's strength, no pair can break and the pair loop is skipped (the
  // same pairs are skipped one by one otherwise: the outcome is identical)
  const std::size_t N = e_.size(), P = p_.size();
  const double bound = (1 - 1e-12) * weakest_breakable_strength_Pa_;
  bool some_at_bound = false;  // (or not finite)
  for (std::size_t i = 0; i < N; ++i) {
    const ElementLaws& L = Uniform ? uniform : laws_of(i);
    const auto inv = law::StressInvariants::of(e_.sxx[i], e_.syy[i], strain ? e_.szz[i] : 0.0,
                                               e_.sxy[i]);
    const double bP = fluid ? L.pore_pressure_factor * (e_.pore_pressure[i] - P0) : 0.0;
    const double dp = L.fracture.equivalent(inv.mean_Pa, inv.eq_Pa, bP);
    e_.dp_stress[i] = dp;
    some_at_bound = some_at_bound || !(dp < bound);
  }
  if (Uniform && !some_at_bound) return;
  for (std::size_t k = 0; k < P; ++k) {
    if (!p_.linked[k] || !p_.breakable[k]) continue;
    const auto i = p_.i[k], j = p_.j[k];
    const bool same = Uniform || e_.material[i] == e_.material[j];
    if (same && std::max(e_.dp_stress[i], e_.dp_stress[j]) < (1 - 1e-12) * p_.strength[k]) continue;
    const double szz = strain ? 0.5 * (e_.szz[i] + e_.szz[j]) : 0.0;
    const auto inv = law::StressInvariants::of(0.5 * (e_.sxx[i] + e_.sxx[j]),
                                               0.5 * (e_.syy[i] + e_.syy[j]), szz,
                                               0.5 * (e_.sxy[i] + e_.sxy[j]));
    const double b = Uniform ? uniform.pore_pressure_factor
                             : 0.5 * (laws_of(i).pore_pressure_factor + laws_of(j).pore_pressure_factor);
    const double bP = fluid ? b * (0.5 * (e_.pore_pressure[i] + e_.pore_pressure[j]) - P0) : 0.0;
    const double dp =
        law::DruckerPrager{p_.strength_ratio[k]}.equivalent(inv.mean_Pa, inv.eq_Pa, bP);
    if (dp >= p_.strength[k]) {
      p_.linked[k] = 0;
      ++broken_;
      const double aP = pair_biot_pressure(i, j);
      const auto rule = law::PostFailure(p_.post_failure[k]);
      p_.contact[k] = law::CoulombContact{p_.friction[k]}.apply(rule, p_.sigma[k], p_.tau[k], aP) ? 1 : 0;
    }
  }
}
template void Simulation::fracture_impl<true>();
template void Simulation::fracture_impl<false>();

// Geometry at the new positions, then the pair forces F = S (sigma n + tau t) (+ viscous pair
// damping on the relative velocity), equal and opposite on i and j, and torques q S tau on both.
void Simulation::pair_forces() {
  const bool u = stages_.uniform_pairs;
  if (periodic_pairs_) u ? pair_forces_impl<true, true>() : pair_forces_impl<false, true>();
  else u ? pair_forces_impl<true, false>() : pair_forces_impl<false, false>();
}

// Periodic: some pair sees j's periodic image (Pairs::shift_x); without such pairs the column is
// absent.
template <bool Uniform, bool Periodic>
void Simulation::pair_forces_impl() {
  const PairConstants u = uniform_;
  const bool damp = stages_.pair_damping;
  const double inv_dt = dt_ > 0 ? 1.0 / dt_ : 0.0;
  const std::size_t P = p_.size();
  double dissipated = 0;
  for (std::size_t k = 0; k < P; ++k) {
    const auto i = p_.i[k], j = p_.j[k];
    const double xj = Periodic ? e_.x[j] + p_.shift_x[k] : e_.x[j];
    const double dx = xj - e_.x[i], dy = e_.y[j] - e_.y[i];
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
