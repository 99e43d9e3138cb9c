// Force mode: the top platen is a rigid body under a servo-controlled force (engine/boundary.hpp).
// A dry elastic sample settles to the target; a saturated plane-strain sample with drained sides
// reproduces Mandel's problem (the centre pore pressure rises above its initial value before it
// decays: the Mandel-Cryer effect), against the closed form of tests/engine/mandel.hpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/run.hpp"
#include "tests/engine/mandel.hpp"
#include "tests/engine/scene_helpers.hpp"

using namespace hca;

// Dry, elastic, plane stress: after the ramp the reaction holds the target stress within 0.5%,
// the strain is sigma/E within 1% (DryElastic measures E to 0.1%; the rest is the servo's
// residual velocity and the waves still decaying), and the platen stays flat (its elements share
// one velocity: the same height to 1e-12 relative).
TEST(ForceMode, DryElasticSampleSettlesToTheTarget) {
  const double q = 30e6;
  const Scene scene = test::scene_of({"sample.element_size=0.0005", "solid.fracture=false",
                                      "loading.mode=force", "loading.target_stress=30e6",
                                      "run.max_time=4e-4"});
  Simulation sim(scene);
  const auto& top = sim.group("top");
  ASSERT_EQ(top.y.kind, DriveKind::servo);
  const double transit = scene.height_m / sim.p_wave_speed();
  const double t_end = scene.loading.ramp_time_s + 40 * transit;
  while (sim.time() < t_end) sim.step();
  const double stress = -sigma_yy_platens(sim), strain = -strain_yy(sim);
  std::printf("force mode: stress/target = %.5f, strain/(q/E) = %.5f\n", stress / q,
              strain / (q / scene.solid.young_modulus_Pa));
  EXPECT_NEAR(stress / q, 1.0, 0.005);
  EXPECT_NEAR(strain / (q / scene.solid.young_modulus_Pa), 1.0, 0.01);
  const auto& e = sim.elements();
  const double y0 = e.y[top.elements.front()];
  double spread = 0;
  for (const auto i : top.elements) spread = std::max(spread, std::abs(e.y[i] - y0));
  EXPECT_LE(spread, 1e-12 * std::abs(y0));
  // the servo's loop gain, reported with the derived numerics, is well inside its bound of 2
  const auto d = sim.derived();
  const double loop = d["boundary_groups"][0]["servo_loop_gain"].get<double>();
  EXPECT_GT(loop, 0.01);
  EXPECT_LT(loop, 0.5);
}

// A run under a held force ends at its duration with status max_time, not as a strength.
TEST(ForceMode, RunEndsAtItsDurationWithStatusMaxTime) {
  const Scene scene = test::scene_of({"sample.width=0.004", "sample.element_size=0.0005",
                                      "solid.fracture=false", "loading.mode=force",
                                      "loading.target_stress=10e6", "run.max_time=5e-5"});
  const auto r = run_scene(scene);
  EXPECT_EQ(r.status, "max_time");
  EXPECT_NE(std::find(r.series.columns.begin(), r.series.columns.end(), "platen_displacement_m"),
            r.series.columns.end());
}

// Mandel's problem: plane strain, biot rule, lateral faces drained at P0, rigid frictionless
// impermeable platens under a constant total force. Material: E = 15 GPa, K = 6.25 GPa (nu =
// 0.1), the base grains and fluid, whose closed-form overshoot is 6.3% of the initial pressure
// (the base material's is 2%, which a curve without overshoot would pass within 1%). The time
// origin is the middle of the ramp; the ramp is 0.7% of the consolidation time a^2/c. Tolerance:
// 1% of the initial (closed-form) pressure at every sampled time from T = c t/a^2 = 0.01 (after the
// elastic waves of the ramp have decayed: the servo platen absorbs them) to T = 1.2.
TEST(ForceMode, MandelCentrePressureFollowsTheClosedForm) {
  const double q = 10e6, ramp = 20e-6;
  const Scene scene = test::scene_of(
      {"scene.plane=strain", "sample.width=0.01", "sample.height=0.01",
       "sample.element_size=0.0005", "solid.young_modulus=15e9", "solid.bulk_modulus=6.25e9",
       "solid.fracture=false", "solid.permeability=1e-15", "fluid.viscosity=1e-3",
       "fluid.pore_volume_rule=biot", "loading.mode=force", "loading.target_stress=10e6",
       "loading.ramp_time=20e-6", "run.max_time=1"});
  Simulation sim(scene);
  const Material& m = sim.materials()[0];
  const double W = sim.lattice().load_width();
  test::MandelInputs in{m.bulk_modulus_Pa, m.shear_modulus_Pa, m.biot_a,
                        test::biot_modulus(m.porosity, 2.2e9, m.biot_a, m.grain_bulk_modulus_Pa),
                        m.permeability_m2 / 1e-3, W / 2};
  const auto mc = test::mandel_constants(in);
  const double p0 = mc.p0_per_stress * q;
  ASSERT_LT(ramp, 0.01 * mc.time_scale_s);
  const auto hist = test::mandel_centre_history(mc);
  ASSERT_GT(hist.ratio_peak, 1.05) << "the material must show a clear overshoot";

  const auto c = sim.centre_element();
  const double xc = sim.lattice().x[c] - W / 2;
  double worst = 0, worst_T = 0, peak_engine = 0;
  const double P0 = 0.1e6;
  int samples = 0;
  for (double T = 0.01; T <= 1.2; T *= 1.05) {
    const double t = ramp / 2 + T * mc.time_scale_s;
    while (sim.time() < t) sim.step();
    const double engine = sim.elements().pore_pressure[c] - P0;
    const double closed = p0 * test::mandel_pressure_ratio(in, xc, sim.time() - ramp / 2);
    const double err = std::abs(engine - closed) / p0;
    if (err > worst) {
      worst = err;
      worst_T = T;
    }
    peak_engine = std::max(peak_engine, engine / p0);
    ++samples;
  }
  std::printf("Mandel: worst |P - closed form| = %.4f p0 at T = %.3f over %d samples; peak %.4f "
              "(closed form %.4f at T = %.3f)\n", worst, worst_T, samples, peak_engine,
              hist.ratio_peak, hist.T_peak);
  EXPECT_GT(samples, 50);
  EXPECT_LE(worst, 0.01) << "worst at T = " << worst_T;
  EXPECT_GT(peak_engine, 1.04) << "the engine's centre pressure overshoots too";
  EXPECT_NEAR(peak_engine, hist.ratio_peak, 0.01);
}
