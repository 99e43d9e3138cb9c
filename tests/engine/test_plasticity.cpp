// Nikolaevskiy plasticity in a whole sample.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/run.hpp"
#include "scene_helpers.hpp"

using namespace hca;

// Elastic-perfectly-plastic uniaxial compression (beta = 0, Lambda = 0, fracture off) plateaus at
// sqrt(3) Y (verification.md sec. 2) within 2% (the tolerance; the return lands each
// element on the surface, the Newton-3 averaging of pair values leaves a small overshoot).
TEST(Plasticity, PerfectPlasticPlateauAtSqrt3Y) {
  const Scene s = test::scene_of({"sample.width=0.005", "sample.element_size=0.00025",
                                  "solid.plasticity=true", "solid.fracture=false",
                                  "solid.internal_friction=0", "solid.dilatancy=0",
                                  "solid.yield_stress=20e6", "loading.strain_rate=25"});
  Simulation sim(s);
  const auto c = test::load_to(sim, 6e-3);
  double plateau = 0;
  int n = 0;
  for (std::size_t k = 0; k < c.strain.size(); ++k)
    if (c.strain[k] > 4e-3) {
      plateau += c.stress[k];
      ++n;
    }
  plateau /= n;
  EXPECT_NEAR(plateau / (std::sqrt(3.0) * 20e6), 1.0, 0.02) << plateau;
  RecordProperty("plateau_ratio", std::to_string(plateau / (std::sqrt(3.0) * 20e6)));
}

// Under lateral constraint (periodic in x, plane strain: eps_xx = eps_zz = 0) the flow rule fixes
// the plastic tangent of the mean stress. With f = beta sigma_mean + tau - Y = 0 kept during flow,
// d tau_trial = 2G |d eps| / sqrt(3) (uniaxial strain path) and d sigma_mean = K (d eps_v - Lambda
// d gamma):  d gamma / |d eps| = (2G/sqrt(3) - beta K) / (G + beta Lambda K), so
//   d sigma_mean / d eps_yy = K (1 + Lambda (2G/sqrt(3) - beta K) / (G + beta Lambda K)).
// Tolerance 3%: the element return is exact, the sample-average includes boundary rows.
TEST(Plasticity, DilatancyRaisesMeanStressUnderConstraint) {
  for (const double Lambda : {0.0, 0.36}) {
    const Scene s = test::scene_of(
        {"scene.plane=strain", "sample.width=0.004", "sample.height=0.004",
         "sample.element_size=0.0002", "sample.periodic_x=true", "solid.plasticity=true",
         "solid.fracture=false", "solid.internal_friction=0.2",
         "solid.dilatancy=" + std::to_string(Lambda), "solid.yield_stress=4e6",
         "loading.strain_rate=25", "loading.platen=bonded"});
    Simulation sim(s);
    const Material& m = sim.materials()[0];
    const double G = m.shear_modulus_Pa, K = m.bulk_modulus_Pa, beta = 0.2;
    const double dg = (2 * G / std::sqrt(3.0) - beta * K) / (G + beta * Lambda * K);
    const double expected = K * (1 + Lambda * dg);
    auto mean_stress = [&] {
      const auto& e = sim.elements();
      double sum = 0;
      int n = 0;
      for (std::size_t i = 0; i < e.size(); ++i) {
        if (e.group[i] != kNoGroup) continue;
        sum += (e.sxx[i] + e.syy[i] + e.szz[i]) / 3;
        ++n;
      }
      return sum / n;
    };
    std::vector<double> strain, mean;
    while (strain_yy(sim) > -4e-3) {
      sim.step();
      if (sim.steps() % 10 == 0) {
        strain.push_back(-strain_yy(sim));
        mean.push_back(-mean_stress());
      }
    }
    // the elastic branch ends at about |eps| = 1e-3 here; fit the plastic branch beyond 2e-3
    const double tangent = test::slope(strain, mean, 2e-3, 4e-3);
    EXPECT_NEAR(tangent / expected, 1.0, 0.03) << "Lambda " << Lambda << " tangent " << tangent;
    double gp = 0;
    for (double g : sim.elements().gamma_p) gp = std::max(gp, g);
    EXPECT_GT(gp, 0.0) << "no plastic flow";
  }
}
