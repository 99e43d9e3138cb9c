// Materials per element: the two kernel paths agree bitwise on one material, two materials in
// series give the series stiffness, layered permeability gives the harmonic-mean flux.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "tests/engine/scene_helpers.hpp"

using namespace hca;

namespace {

// The uniaxial test with two materials in layers across the load: rows below `split` (a
// fraction of the rows) are material 0, the others material 1.
class TwoLayerUniaxial : public UniaxialProtocol {
 public:
  TwoLayerUniaxial(const Scene& s, Material below, Material above, double split = 0.5)
      : UniaxialProtocol(s), below_(below), above_(above), split_(split) {}
  std::vector<Material> materials() const override { return {below_, above_}; }
  std::uint16_t material_of(const Lattice& L, std::size_t i) const override {
    return L.row[i] < int(std::lround(split_ * (L.rows - 1))) ? 0 : 1;
  }

 private:
  Material below_, above_;
  double split_;
};

Material material(double E, double K) {
  Material m;
  m.young_modulus_Pa = E;
  m.bulk_modulus_Pa = K;
  m.derive();
  return m;
}

// Every state column of two samples, compared bit for bit.
void expect_same_state(const Simulation& a, const Simulation& b) {
  const auto &ea = a.elements(), &eb = b.elements();
  ASSERT_EQ(ea.size(), eb.size());
  for (std::size_t i = 0; i < ea.size(); ++i) {
    ASSERT_EQ(ea.x[i], eb.x[i]) << i;
    ASSERT_EQ(ea.y[i], eb.y[i]) << i;
    ASSERT_EQ(ea.vx[i], eb.vx[i]) << i;
    ASSERT_EQ(ea.omega[i], eb.omega[i]) << i;
    ASSERT_EQ(ea.sxx[i], eb.sxx[i]) << i;
    ASSERT_EQ(ea.syy[i], eb.syy[i]) << i;
    ASSERT_EQ(ea.sxy[i], eb.sxy[i]) << i;
    if (!ea.szz.empty()) {
      ASSERT_EQ(ea.szz[i], eb.szz[i]) << i;
    }
    if (!ea.pore_pressure.empty()) {
      ASSERT_EQ(ea.pore_pressure[i], eb.pore_pressure[i]) << i;
      ASSERT_EQ(ea.fluid_mass[i], eb.fluid_mass[i]) << i;
      ASSERT_EQ(ea.pore_volume[i], eb.pore_volume[i]) << i;
    }
    if (!ea.gamma_p.empty()) {
      ASSERT_EQ(ea.gamma_p[i], eb.gamma_p[i]) << i;
    }
  }
  const auto &pa = a.pairs(), &pb = b.pairs();
  for (std::size_t k = 0; k < pa.size(); ++k) {
    ASSERT_EQ(pa.sigma[k], pb.sigma[k]) << k;
    ASSERT_EQ(pa.tau[k], pb.tau[k]) << k;
    ASSERT_EQ(pa.linked[k], pb.linked[k]) << k;
  }
  EXPECT_EQ(a.broken_pairs(), b.broken_pairs());
}

void compare_paths(const Scene& scene, int steps_after_break) {
  Simulation fast(scene), general(scene, SimOptions{.uniform_fast_path = false});
  ASSERT_TRUE(fast.stages().uniform_materials);
  ASSERT_TRUE(fast.stages().uniform_pairs);
  ASSERT_FALSE(general.stages().uniform_materials);
  ASSERT_FALSE(general.stages().uniform_pairs);
  int after = 0;
  for (int k = 0; k < 400000 && after < steps_after_break; ++k) {
    fast.step();
    general.step();
    if (fast.broken_pairs() > 0) ++after;
  }
  ASSERT_GT(fast.broken_pairs(), 0) << "the comparison must reach fracture";
  expect_same_state(fast, general);
}

}  // namespace

// One material through the uniform and the per-element kernels: the same bits, through fracture.
TEST(Materials, UniformAndPerElementPathsAgreeBitwiseDry) {
  compare_paths(test::scene_of({"sample.width=0.004", "sample.height=0.006",
                                "sample.element_size=0.0004", "loading.strain_rate=200"}),
                300);
}

// Periodic in x: the pair loops read j's periodic image (Pairs::shift_x, absent otherwise).
TEST(Materials, UniformAndPerElementPathsAgreeBitwisePeriodic) {
  const Scene s = test::scene_of({"sample.width=0.004", "sample.height=0.006",
                                  "sample.element_size=0.0004", "loading.strain_rate=200",
                                  "sample.periodic_x=true"});
  ASSERT_FALSE(Simulation(s).pairs().shift_x.empty());
  ASSERT_TRUE(Simulation(test::scene_of({"sample.element_size=0.0004"})).pairs().shift_x.empty());
  compare_paths(s, 300);
}

TEST(Materials, UniformAndPerElementPathsAgreeBitwiseWetPlasticPlaneStrain) {
  compare_paths(test::scene_of({"sample.width=0.004", "sample.height=0.006",
                                "sample.element_size=0.0004", "loading.strain_rate=200",
                                "scene.plane=strain", "solid.plasticity=true",
                                "solid.yield_stress=15e6", "solid.permeability=1e-14",
                                "fluid.viscosity=1e-3"}),
                300);
}

// Two layers in series along the load, equal nu, E differing by 2x: the sample's modulus is the
// series value H / (H0/E0 + H1/E1), measured on the rows' centre distances (the pairs of the
// interface gap have the harmonic-mean stiffness of the two materials, half in each). Measured:
// +0.016%. The 0.5% tolerance (the issue asks 1%) leaves room for the lateral mismatch at the
// interface (equal nu, unequal lateral strain) and the ~0.1% geometric nonlinearity of
// DryElastic.
TEST(Materials, TwoMaterialsInSeriesGiveTheSeriesStiffness) {
  const Scene scene = test::scene_of({"sample.element_size=0.0005", "loading.strain_rate=25",
                                      "solid.fracture=false"});
  const Material stiff = material(15e9, 12.5e9), soft = material(7.5e9, 6.25e9);  // nu = 0.3
  ASSERT_NEAR(stiff.poisson_ratio, soft.poisson_ratio, 1e-12);
  Simulation sim(scene, std::make_unique<TwoLayerUniaxial>(scene, stiff, soft));
  ASSERT_FALSE(sim.stages().uniform_materials);
  const auto& L = sim.lattice();
  const int split = int(std::lround(0.5 * (L.rows - 1)));
  // gaps between rows: rows 0..split-1 are stiff, split..rows-1 soft; the gap split-1 | split is
  // the interface (half a gap in each material)
  const double gap = L.row_spacing();
  const double h_stiff = (split - 1 + 0.5) * gap, h_soft = (L.rows - 1 - split + 0.5) * gap;
  const double E_series = (h_stiff + h_soft) / (h_stiff / stiff.young_modulus_Pa +
                                                h_soft / soft.young_modulus_Pa);
  const auto c = test::load_to(sim, 1.5e-3);
  const double E = test::slope(c.strain, c.stress, 0.5e-3, 1.4e-3);  // loading sense
  std::printf("two layers in series: E / E_series = %.5f\n", E / E_series);
  EXPECT_NEAR(E / E_series, 1.0, 0.005) << "E = " << E << ", series " << E_series;
}

// Steady flow across two permeability layers (rigid skeleton, bottom row held at P1, top row at
// P2, lateral faces impermeable): the flux through the sample is (P1 - P2) W rho / (eta sum
// h_i / k_i), the harmonic mean of the layers, with h measured between row centres as above.
// Measured: equal to 1e-5. Tolerance 1e-3: the density varies by 4.5e-4 along the column and the
// expected value uses its mean.
TEST(Materials, LayeredPermeabilityGivesTheHarmonicMeanFlux) {
  const Scene scene = test::scene_of(
      {"sample.width=0.004", "sample.height=0.008", "sample.element_size=0.0004",
       "fluid.skeleton=rigid", "fluid.viscosity=1e-3", "fluid.boundary_left=impermeable",
       "fluid.boundary_right=impermeable", "fluid.filtration=implicit"});
  Material a = scene.solid, b = scene.solid;
  a.permeability_m2 = 1e-12;
  b.permeability_m2 = 1e-13;
  Simulation sim(scene, std::make_unique<TwoLayerUniaxial>(scene, a, b));
  ASSERT_TRUE(sim.stages().filtration);
  const auto& L = sim.lattice();
  std::vector<std::uint32_t> bottom, top;
  for (std::size_t i = 0; i < L.size(); ++i) {
    if (L.row[i] == 0) bottom.push_back(std::uint32_t(i));
    if (L.row[i] == L.rows - 1) top.push_back(std::uint32_t(i));
  }
  const double P1 = 1.1e6, P2 = 0.1e6, eta = 1e-3;
  sim.hold_pressure(bottom, P1);
  sim.hold_pressure(top, P2);
  // diffusion time of the less permeable layer over the whole height, H^2 phi eta / (k K_fl):
  // run 20 of them
  const double t_end = 20 * scene.height_m * scene.height_m * 0.1 * eta / (1e-13 * 2.2e9);
  while (sim.time() < t_end) sim.step();
  // flux through the gap between the two middle rows of each layer: sum of rho C (P_j - P_i)
  const auto& e = sim.elements();
  const auto& p = sim.pairs();
  auto flux_across = [&](int row) {  // through the gap row | row + 1, upwards (kg/s per m)
    double q = 0;
    for (std::size_t k = 0; k < p.size(); ++k) {
      const int ri = L.row[p.i[k]], rj = L.row[p.j[k]];
      if (std::min(ri, rj) != row || std::max(ri, rj) != row + 1) continue;
      const auto lo = ri < rj ? p.i[k] : p.j[k], hi = ri < rj ? p.j[k] : p.i[k];
      const double rho = 0.5 * (e.fluid_mass[lo] / e.pore_volume[lo] + e.fluid_mass[hi] / e.pore_volume[hi]);
      q += rho * p.conductance[k] * (e.pore_pressure[lo] - e.pore_pressure[hi]);
    }
    return q;
  };
  const int split = int(std::lround(0.5 * (L.rows - 1)));
  const double gap = L.row_spacing();
  const double h_a = (split - 1 + 0.5) * gap, h_b = (L.rows - 1 - split + 0.5) * gap;
  const double rho_mean = 1000 * (1 + (0.5 * (P1 + P2) - 0.1e6) / 2.2e9);
  const double expected = (P1 - P2) * L.load_width() * rho_mean /
                          (eta * (h_a / a.permeability_m2 + h_b / b.permeability_m2));
  const double q_a = flux_across(split / 2), q_b = flux_across((split + L.rows - 1) / 2);
  std::printf("layered permeability: flux / harmonic = %.5f (layers %.6f apart)\n", q_b / expected,
              q_a / q_b - 1);
  EXPECT_NEAR(q_a / q_b, 1.0, 1e-3) << "steady: the same flux through both layers";
  EXPECT_NEAR(q_b / expected, 1.0, 1e-3) << "flux " << q_b << " kg/(s m), harmonic " << expected;
}
