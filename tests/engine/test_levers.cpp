// The speed levers, each checked where it is used against the run it replaces, within the error
// bound docs/benchmarks.md states for it: the reused factorization of the implicit filtration, the
// drained-limit shortcut and mass scaling.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "engine/run.hpp"
#include "scene_helpers.hpp"

using namespace hca;

namespace {

Scene wet(std::initializer_list<std::string> extra) { return test::wet_scene(extra); }

double outcome(const RunResult& r, const char* key) {
  EXPECT_EQ(r.status, "ok") << r.message;
  return r.outcomes[key].is_number() ? r.outcomes[key].get<double>() : NAN;
}

// relative difference of an outcome of two runs, x / y - 1
double rel(const RunResult& x, const RunResult& y, const char* key) {
  return outcome(x, key) / outcome(y, key) - 1;
}

std::string set(const char* key, double v) {
  char b[96];
  std::snprintf(b, sizeof b, "%s=%.17g", key, v);
  return b;
}

}  // namespace

// The implicit filtration preconditioned by a kept Cholesky factorization solves the same system
// to the same tolerance as CG with a Jacobi preconditioner: the pressure fields agree to the
// solver tolerance, with far fewer iterations and few factorizations (drained end, A = 6e4 Pa).
TEST(Levers, ReusedFactorizationGivesTheJacobiAnswer) {
  const Scene s = wet({"solid.permeability=1e-12", "fluid.filtration=implicit"});
  SimOptions jacobi;
  jacobi.reuse_factorization = false;
  Simulation a(s), b(s, jacobi);
  test::load_to(a, 1.5e-3);
  test::load_to(b, 1.5e-3);
  ASSERT_EQ(a.steps(), b.steps());
  double worst = 0;
  for (std::size_t i = 0; i < a.elements().size(); ++i)
    worst = std::max(worst, std::abs(a.elements().pore_pressure[i] - b.elements().pore_pressure[i]));
  const double excess = b.elements().pore_pressure[b.centre_element()] - 0.1e6;
  const auto& la = a.fluid_ledger();
  const auto& lb = b.fluid_ledger();
  std::printf("steps %lld: iterations %lld (reused) vs %lld (Jacobi), factorizations %lld; "
              "largest pressure difference %.3g Pa (centre excess %.3g Pa)\n",
              (long long)a.steps(), (long long)la.implicit_iterations,
              (long long)lb.implicit_iterations, (long long)la.implicit_factorizations, worst, excess);
  EXPECT_EQ(la.implicit_unconverged_steps, 0);
  EXPECT_LT(worst, 1e-6 * std::abs(excess) + 1e-3);
  EXPECT_LT(la.implicit_iterations * 5, lb.implicit_iterations);
  EXPECT_LT(la.implicit_factorizations * 20, a.steps());
}

// The drained limit replaces filtration only below fluid.drained_limit_ratio, and there it moves
// the strength and the first failure by less than the stated bound, 1% of the panel's transition
// sigma_max - sigma_min (sigma_c = 70 MPa minus eq. 11: 7.2 MPa for b = 0.1, 37.4 MPa for b = 1),
// at the largest ratio allowed (0.005). The error grows about as ratio x the transition: measured
// at ratio 0.0045 (W/d = 20), b = 0.1: peak 1.1e-4 and first failure 4.2e-4 of sigma (0.1% and
// 0.4% of the transition); b = 1 is printed below; at ratio 0.045 (b = 0.1) it was 3.8e-3 of
// sigma (4%), which is why the key stops at 0.005.
TEST(Levers, DrainedLimitWithinItsBound) {
  const double k0 = 1e-12;
  const double r0 = Simulation(wet({set("solid.permeability", k0)})).derived()["filtration_time_ratio"];
  const double k = k0 * r0 / 0.0045;  // ratio 0.0045, just inside the largest allowed 0.005
  for (const auto& [b, transition] : {std::pair{0.1, 70e6 - 62.82e6}, std::pair{1.0, 70e6 - 32.65e6}}) {
    const std::string bset = set("solid.pore_pressure_factor", b);
    const auto full = run_scene(wet({set("solid.permeability", k), bset}));
    const Scene cut = wet({set("solid.permeability", k), bset, "fluid.drained_limit_ratio=0.005"});
    ASSERT_EQ(Simulation(cut).stages().names().back(), "drained_limit(no_filtration)");
    const auto fast = run_scene(cut);
    const double ds = (outcome(fast, "strength_Pa") - outcome(full, "strength_Pa")) / transition;
    const double df = (outcome(fast, "first_failure_stress_Pa") -
                       outcome(full, "first_failure_stress_Pa")) / transition;
    std::printf("b = %g, ratio 0.0045 (k = %.3g m^2): drained limit vs filtration, as fractions of "
                "the transition: peak %+.2e, first failure %+.2e\n", b, k, ds, df);
    EXPECT_LT(std::abs(ds), 0.01) << "b = " << b;
    EXPECT_LT(std::abs(df), 0.01) << "b = " << b;
  }
  // above the threshold the filtration runs
  const Scene slower = wet({set("solid.permeability", k0 * r0 / 0.006), "fluid.drained_limit_ratio=0.005"});
  EXPECT_NE(Simulation(slower).stages().names().back(), "drained_limit(no_filtration)");
}

// Mass scaling: a run at 5 1/s with the inertia of 25 1/s is the 25 1/s run at the same A_fluid
// in time stretched by 5 (similarity, to rounding), and it agrees with the physical 5 1/s run
// within the bound that the quasi-static skeleton allows (the rate difference of physical runs).
TEST(Levers, MassScalingIsTheFastRunInStretchedTime) {
  const double k25 = 1e-14;  // A = 6.25e6 Pa at 25 1/s: the transition
  const auto fast = run_scene(wet({set("solid.permeability", k25)}));
  const Scene scaled_scene = wet({"loading.strain_rate=5", set("solid.permeability", k25 / 5),
                                  "numerics.inertia_strain_rate=25"});
  EXPECT_DOUBLE_EQ(scaled_scene.numerics.mass_scale, 25.0);
  const auto scaled = run_scene(scaled_scene);
  const auto physical = run_scene(wet({"loading.strain_rate=5", set("solid.permeability", k25 / 5)}));
  std::printf("scaled 5 1/s vs 25 1/s: strength %+.2e, first failure %+.2e, steps %lld vs %lld\n",
              rel(scaled, fast, "strength_Pa"), rel(scaled, fast, "first_failure_stress_Pa"),
              (long long)scaled.outcomes["steps"].get<std::int64_t>(),
              (long long)fast.outcomes["steps"].get<std::int64_t>());
  std::printf("scaled vs physical 5 1/s: strength %+.2e, first failure %+.2e\n",
              rel(scaled, physical, "strength_Pa"), rel(scaled, physical, "first_failure_stress_Pa"));
  // measured 9e-16 and 3e-16 (the same steps, the same arithmetic up to the time scale)
  EXPECT_LT(std::abs(rel(scaled, fast, "strength_Pa")), 1e-9);
  EXPECT_LT(std::abs(rel(scaled, fast, "first_failure_stress_Pa")), 1e-9);
  // measured: peak 1.77e-3 (1.6% of the b = 0.1 transition: the 25 1/s peak is not quite
  // quasi-static), first failure 6.7e-5; bounds 2.5e-3 and 3e-4
  EXPECT_LT(std::abs(rel(scaled, physical, "strength_Pa")), 2.5e-3);
  EXPECT_LT(std::abs(rel(scaled, physical, "first_failure_stress_Pa")), 3e-4);
}

// The guard: an inertia rate that would make the skeleton dynamic is refused, naming the key.
TEST(Levers, MassScalingRefusesADynamicInertia) {
  try {
    wet({"loading.strain_rate=5", "numerics.inertia_strain_rate=400"});
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("numerics.inertia_strain_rate"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(wet({"loading.strain_rate=5", "numerics.inertia_strain_rate=25"}));
}

// Mass scaling in the shear scene, at its own guard (inertia number 0.037: the sample of Figs. 4-7
// at 50 1/s, the largest rate the shear front measured quasi-static; docs/model.md). A run at
// 12.5 1/s with the inertia of 50 1/s, at the same A' = eta eps_dot L^2/(4k) = 200 MPa, is the
// 50 1/s run in stretched time (to rounding) and agrees with the physical 12.5 1/s run within the
// rate difference the front measured; an inertia rate just past the guard is refused.
TEST(Levers, ShearMassScalingAtItsGuard) {
  auto shear = [](double rate, double inertia_rate) {
    const double k = 1e-3 * rate * 0.01 * 0.01 / (4 * 2e8);  // A' = 200 MPa
    ParamSet p;
    p.file = "<test>";
    for (const auto& s : {std::string("scene.kind=shear"), std::string("sample.height=0.01"),
                          std::string("sample.element_size=0.00024"), std::string("fluid.viscosity=1e-3"),
                          set("solid.permeability", k), set("loading.strain_rate", rate),
                          set("numerics.inertia_strain_rate", inertia_rate),
                          // the hardening of the lever's measurement (docs/benchmarks.md), which
                          // fractures at 0.7 % shear strain (at the default 0.3 GPa: 3.5 %)
                          std::string("interface.hardening_modulus=2e9")})
      apply_override(p, s, "<test>");
    return resolve_scene(p);
  };
  // the guard: 50 1/s (0.0369) is accepted, 51 1/s (0.0377) is refused with the kind's number
  EXPECT_NO_THROW(shear(12.5, 50));
  try {
    shear(12.5, 51);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("numerics.inertia_strain_rate"), std::string::npos) << m;
    EXPECT_NE(m.find("0.037 measured quasi-static in a shear scene"), std::string::npos) << m;
    EXPECT_NE(m.find("up to 50.08 1/s"), std::string::npos) << m;
  }
  const auto fast = run_scene(shear(50, 0));
  const Scene scaled_scene = shear(12.5, 50);
  EXPECT_DOUBLE_EQ(scaled_scene.numerics.mass_scale, 16.0);
  const auto scaled = run_scene(scaled_scene);
  const auto physical = run_scene(shear(12.5, 0));
  std::printf("shear, scaled 12.5 1/s vs 50 1/s: tau_c %+.2e, first failure %+.2e\n",
              rel(scaled, fast, "strength_Pa"), rel(scaled, fast, "first_failure_stress_Pa"));
  std::printf("shear, scaled vs physical 12.5 1/s: tau_c %+.2e, first failure %+.2e\n",
              rel(scaled, physical, "strength_Pa"), rel(scaled, physical, "first_failure_stress_Pa"));
  EXPECT_LT(std::abs(rel(scaled, fast, "strength_Pa")), 1e-9);
  EXPECT_LT(std::abs(rel(scaled, fast, "first_failure_stress_Pa")), 1e-9);
  // Measured here (48 row spacings, 3 layer rows): tau_c +6.0e-3, first failure +9.8e-4. The
  // front (96 spacings, A' = 200 MPa) has 50 against 12.5 1/s at tau_c +0.33%, first failure
  // +0.11%. tau_c scatters by about 0.5% between rates where the layer decides where it breaks
  // (the front at k = 0: 25 against 12.5 1/s, -0.505%), so its bound sits above that scatter at
  // 0.75%; the first failure, which does not scatter, keeps 0.2%
  EXPECT_LT(std::abs(rel(scaled, physical, "strength_Pa")), 7.5e-3);
  EXPECT_LT(std::abs(rel(scaled, physical, "first_failure_stress_Pa")), 2e-3);
}
