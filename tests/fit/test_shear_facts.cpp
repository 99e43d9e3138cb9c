// The shear facts' verdict rules (fit/shear_facts.hpp; docs/results.md, "Verdict rules") on
// synthetic records, on both sides of every threshold.
#include <gtest/gtest.h>

#include <cmath>

#include "fit/shear_facts.hpp"

using namespace hca::fit::facts;

namespace {

// A run at A' (NaN: k = 0) whose records pass every pressure rule by default: the layer's centre
// and the blocks start at 16 MPa; the sigma'_mean rows are set per point below.
RunRecord run(double a, double centre_peak = 0, double blocks_peak = 16e6) {
  RunRecord r;
  r.run_id = "r";
  r.a_prime_Pa = a;
  r.rate_1_s = 50;
  r.centre_start_Pa = 16e6;
  r.centre_peak_Pa = centre_peak;
  r.bottom_peak_Pa = r.top_peak_Pa = centre_peak + 1e6;
  r.blocks_start_Pa = 16e6;
  r.blocks_peak_Pa = blocks_peak;
  r.eff_centre_Pa = r.eff_bottom_Pa = r.eff_top_Pa = -30e6;
  return r;
}

State fact(const std::vector<RunRecord>& runs, const char* id) {
  for (const Verdict& v : pressure_facts(runs))
    if (v.id == id) return v.state;
  ADD_FAILURE() << "no fact " << id;
  return State::untestable;
}

const double kNaN = std::nan("");

}  // namespace

TEST(ShearFacts, F1ZeroIsFivePercentOfTheStart) {
  EXPECT_EQ(fact({run(kNaN, 0.049 * 16e6)}, "F1"), State::holds);
  EXPECT_EQ(fact({run(kNaN, 0.051 * 16e6)}, "F1"), State::fails);
  // every k = 0 run must hold
  EXPECT_EQ(fact({run(kNaN, 0), run(kNaN, 0.06 * 16e6)}, "F1"), State::fails);
  EXPECT_EQ(fact({run(2e11, 0)}, "F1"), State::untestable);  // no k = 0 run
  RunRecord old = run(kNaN, 0);
  old.centre_peak_Pa = kNaN;  // a store without the records
  EXPECT_EQ(fact({old}, "F1"), State::untestable);
}

TEST(ShearFacts, F2NeedsTheLayerAtZeroAndTheBlocksRisingTwoPercent) {
  EXPECT_EQ(fact({run(2e11, 0, 1.021 * 16e6)}, "F2"), State::holds);
  EXPECT_EQ(fact({run(2e11, 0, 1.019 * 16e6)}, "F2"), State::fails);
  EXPECT_EQ(fact({run(2e11, 0.06 * 16e6, 1.1 * 16e6)}, "F2"), State::fails);
  EXPECT_EQ(fact({run(2.01e11, 0, 1.1 * 16e6)}, "F2"), State::holds);  // within 1 % of 2e5 MPa
  EXPECT_EQ(fact({run(2.1e11, 0, 1.1 * 16e6)}, "F2"), State::untestable);
}

TEST(ShearFacts, F3TheBlocksFallTwoPercent) {
  EXPECT_EQ(fact({run(2e7, 0, 0.979 * 16e6)}, "F3"), State::holds);
  EXPECT_EQ(fact({run(2e7, 0, 0.981 * 16e6)}, "F3"), State::fails);
  EXPECT_EQ(fact({run(2e8, 0, 0.5 * 16e6)}, "F3"), State::untestable);
}

TEST(ShearFacts, F4NonZeroAndLowestAtTheCentre) {
  RunRecord r = run(2e6, 0.051 * 16e6);
  EXPECT_EQ(fact({r}, "F4"), State::holds);
  r.centre_peak_Pa = 0.049 * 16e6;  // zero
  r.bottom_peak_Pa = r.top_peak_Pa = 2e6;
  EXPECT_EQ(fact({r}, "F4"), State::fails);
  r = run(2e6, 5e6);
  r.top_peak_Pa = 4.9e6;  // an edge row below the centre
  EXPECT_EQ(fact({r}, "F4"), State::fails);
}

TEST(ShearFacts, F5EveryRunAtOrBelowTwoMegapascalsAlmostZero) {
  EXPECT_EQ(fact({run(2e6, 0, 0.099 * 16e6), run(2e5, 0, 0.05 * 16e6)}, "F5"), State::holds);
  EXPECT_EQ(fact({run(2e6, 0, 0.099 * 16e6), run(2e5, 0, 0.101 * 16e6)}, "F5"), State::fails);
  EXPECT_EQ(fact({run(2e7, 0, 0)}, "F5"), State::untestable);
}

TEST(ShearFacts, F6UniformEdgeMaximaMoreUniform) {
  RunRecord large = run(2e11), mid = run(2e7), small = run(2e6);
  mid.eff_bottom_Pa = mid.eff_top_Pa = -1.051 * 30e6;  // edges 5.1 % over the centre in modulus
  small.eff_bottom_Pa = small.eff_top_Pa = -1.03 * 30e6;
  large.eff_bottom_Pa = -1.019 * 30e6;
  EXPECT_EQ(fact({large, mid, small}, "F6"), State::holds);
  RunRecord l2 = large;
  l2.eff_bottom_Pa = -1.021 * 30e6;  // not uniform at 2e5 MPa
  EXPECT_EQ(fact({l2, mid, small}, "F6"), State::fails);
  RunRecord m2 = mid;
  m2.eff_top_Pa = -1.049 * 30e6;  // one edge short of 5 %
  EXPECT_EQ(fact({large, m2, small}, "F6"), State::fails);
  RunRecord s2 = small;
  s2.eff_top_Pa = -1.052 * 30e6;  // less uniform at 2 than at 20 MPa
  EXPECT_EQ(fact({large, mid, s2}, "F6"), State::fails);
  EXPECT_EQ(fact({large, mid}, "F6"), State::untestable);
  // a 2-row layer: its centre row is an edge row
  for (RunRecord* r : {&large, &mid, &small}) r->layer_rows = 2;
  EXPECT_EQ(fact({large, mid, small}, "F6"), State::untestable);
  EXPECT_EQ(fact({small}, "F4"), State::untestable);
}

TEST(ShearFacts, StrengthFactsBothSides) {
  auto state = [](const StrengthInputs& s, int k) { return strength_facts(s)[k].state; };
  StrengthInputs s;
  EXPECT_EQ(state(s, 0), State::untestable);
  s.q = 0.55 * 1.19;
  EXPECT_EQ(state(s, 0), State::holds);
  s.q = 0.55 * 1.21;
  EXPECT_EQ(state(s, 0), State::fails);
  s.minimum = true;
  EXPECT_EQ(state(s, 1), State::holds);
  s.minimum = false;
  EXPECT_EQ(state(s, 1), State::fails);
  s.merge_spread = 0.019;
  s.amplitude_falls = true;
  EXPECT_EQ(state(s, 2), State::holds);
  s.merge_spread = 0.021;
  EXPECT_EQ(state(s, 2), State::fails);
  s.merge_spread = 0.01;
  s.amplitude_falls = false;
  EXPECT_EQ(state(s, 2), State::fails);
  s.m_high = -0.55 * 1.29;  // signs may be lost: magnitudes compared
  s.m_low = 2 * 0.71;
  EXPECT_EQ(state(s, 3), State::holds);
  s.m_low = 2 * 0.69;
  EXPECT_EQ(state(s, 3), State::fails);
  s.held_k0_Pa = 100e6 * 1.009;
  s.impermeable_k0_Pa = 100e6;
  EXPECT_EQ(state(s, 4), State::holds);
  s.held_k0_Pa = 100e6 * 1.011;
  EXPECT_EQ(state(s, 4), State::fails);
}

TEST(ShearFacts, NoiseWidensOnlyAThresholdItCannotTellApart) {
  RunRecord a = run(2e7, 0.5e6, 15e6), b = a;
  b.rate_1_s = 12.5;
  b.blocks_peak_Pa = 15.5e6;  // blocks ratio differs by 0.03125 > the 2 % width
  const Noise n = noise_of({a, b});
  EXPECT_EQ(n.pairs, 1);
  EXPECT_NEAR(n.blocks_ratio, 0.03125, 1e-12);
  EXPECT_NEAR(n.centre_ratio, 0.0, 1e-12);
  std::vector<std::string> why;
  const Thresholds w = widened({}, n, why);
  EXPECT_NEAR(w.change, 0.0625, 1e-12);   // widened once, to twice the noise
  EXPECT_EQ(w.almost_zero, 0.10);          // 10 % is above the noise: stands
  EXPECT_EQ(w.zero, 0.05);
  EXPECT_EQ(why.size(), 1u);
  RunRecord c = a;  // the same rate: no pair
  EXPECT_EQ(noise_of({a, c}).pairs, 0);
}

TEST(ShearFacts, ChooseHIsTheGeometricMiddleOfTheAdmissibleRange) {
  auto setting = [](double h, bool ok, int band_runs = 7) {
    Setting s;
    s.h_Pa = h;
    s.yield_Pa = 21.7e6;
    s.runs = 7;
    s.band_runs = band_runs;
    for (const char* id : {"F1", "F2", "F3", "F4", "F5", "F6"})
      s.facts.push_back({id, "", "", "", ok || std::string(id) == "F4" ? State::holds : State::fails});
    return s;
  };
  Choice c = choose_h({setting(0.1e9, true, 6), setting(0.3e9, true), setting(0.5e9, true), setting(1.2e9, true),
                       setting(2e9, false)});
  ASSERT_TRUE(c.any_admissible);
  EXPECT_DOUBLE_EQ(c.h_lo_Pa, 0.3e9);  // 0.1 GPa: a run without band fracture
  EXPECT_DOUBLE_EQ(c.h_hi_Pa, 1.2e9);
  EXPECT_DOUBLE_EQ(c.h_Pa, 0.6e9);
  // none admissible: the band-fracture setting with the most of the four, ties to the larger h
  Setting a = setting(0.3e9, false), b = setting(1e9, false), d = setting(0.2e9, true, 5);
  a.facts[0].state = b.facts[0].state = State::holds;
  c = choose_h({a, b, d});
  EXPECT_FALSE(c.any_admissible);
  EXPECT_TRUE(c.any_setting);
  EXPECT_DOUBLE_EQ(c.h_Pa, 1e9);
  b.facts[0].state = State::fails;
  EXPECT_DOUBLE_EQ(choose_h({a, b, d}).h_Pa, 0.3e9);
}
