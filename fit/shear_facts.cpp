// The shear facts' verdict rules (fit/shear_facts.hpp; docs/results.md, "Verdict rules").
#include "fit/shear_facts.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

#include <fmt/format.h>

namespace hca::fit::facts {

namespace {
constexpr double kLargeA = 2e11, kMidA = 2e7, kSmallA = 2e6;  // Pa: the paper's points

bool finite_all(std::initializer_list<double> v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

std::string pct(double f) { return fmt::format("{:.2f} %", 100 * f); }

// A rule judged on every run at a point: the state and the measured text ("a; b" per run).
struct Judged {
  State state = State::untestable;
  std::string measured;
};

Judged judge(const std::vector<const RunRecord*>& at, const std::function<bool(const RunRecord&)>& has,
             const std::function<bool(const RunRecord&)>& holds,
             const std::function<std::string(const RunRecord&)>& text) {
  Judged j;
  if (at.empty()) return j;
  bool all = true;
  for (const RunRecord* r : at) {
    if (!has(*r)) return {State::untestable, "a run without the records (a store older than hca-model-3)"};
    all = all && holds(*r);
    j.measured += fmt::format("{}{} ({:g} 1/s)", j.measured.empty() ? "" : "; ", text(*r), r->rate_1_s);
  }
  j.state = all ? State::holds : State::fails;
  return j;
}

std::vector<const RunRecord*> select(const std::vector<RunRecord>& runs, const std::function<bool(const RunRecord&)>& f) {
  std::vector<const RunRecord*> v;
  for (const RunRecord& r : runs)
    if (f(r)) v.push_back(&r);
  return v;
}

double ratio(double peak, double start) { return peak / start; }
// The larger relative edge-to-centre difference of sigma'_mean.
double edge_spread(const RunRecord& r) {
  return std::max(std::abs(r.eff_bottom_Pa - r.eff_centre_Pa), std::abs(r.eff_top_Pa - r.eff_centre_Pa)) /
         std::abs(r.eff_centre_Pa);
}
}  // namespace

bool RunRecord::undrained() const { return !std::isfinite(a_prime_Pa); }

const char* state_text(State s) {
  switch (s) {
    case State::holds: return "holds";
    case State::fails: return "fails";
    case State::untestable: return "not testable here";
  }
  return "?";
}

bool at_a_prime(const RunRecord& r, double a) { return !r.undrained() && std::abs(r.a_prime_Pa / a - 1) <= 0.01; }

std::vector<Verdict> pressure_facts(const std::vector<RunRecord>& runs, const Thresholds& t) {
  auto has_centre = [](const RunRecord& r) { return finite_all({r.centre_start_Pa, r.centre_peak_Pa}) && r.centre_start_Pa > 0; };
  auto has_blocks = [](const RunRecord& r) { return finite_all({r.blocks_start_Pa, r.blocks_peak_Pa}) && r.blocks_start_Pa > 0; };
  auto zero = [&](const RunRecord& r) { return r.centre_peak_Pa <= t.zero * r.centre_start_Pa; };
  auto centre_text = [](const RunRecord& r) {
    return fmt::format("layer centre {:.3g} → {:.3g} MPa ({})", r.centre_start_Pa / 1e6, r.centre_peak_Pa / 1e6,
                       pct(ratio(r.centre_peak_Pa, r.centre_start_Pa)));
  };
  auto blocks_text = [](const RunRecord& r) {
    return fmt::format("blocks {:.3g} → {:.3g} MPa ({:+.1f} %)", r.blocks_start_Pa / 1e6, r.blocks_peak_Pa / 1e6,
                       100 * (ratio(r.blocks_peak_Pa, r.blocks_start_Pa) - 1));
  };
  const auto k0 = select(runs, [](const RunRecord& r) { return r.undrained(); });
  const auto large = select(runs, [](const RunRecord& r) { return at_a_prime(r, kLargeA); });
  const auto mid = select(runs, [](const RunRecord& r) { return at_a_prime(r, kMidA); });
  const auto small = select(runs, [](const RunRecord& r) { return at_a_prime(r, kSmallA); });
  const auto smaller = select(runs, [](const RunRecord& r) { return !r.undrained() && r.a_prime_Pa <= 1.01 * kSmallA; });

  std::vector<Verdict> v;
  auto add = [&](const char* id, const char* paper, std::string threshold, const Judged& j) {
    v.push_back({id, paper, j.measured, std::move(threshold), j.state});
  };
  add("F1", "k = 0: the layer's pressure drops to zero",
      fmt::format("layer centre at the peak ≤ {:.3g} % of its stage-2 start", 100 * t.zero),
      judge(k0, has_centre, zero, centre_text));
  add("F2", "A' = 2·10⁵ MPa: the layer's pressure is zero, the blocks' rises",
      fmt::format("layer centre ≤ {:.3g} % of its start; blocks ≥ +{:.3g} %", 100 * t.zero, 100 * t.change),
      judge(large, [&](const RunRecord& r) { return has_centre(r) && has_blocks(r); },
            [&](const RunRecord& r) { return zero(r) && r.blocks_peak_Pa >= (1 + t.change) * r.blocks_start_Pa; },
            [&](const RunRecord& r) { return centre_text(r) + ", " + blocks_text(r); }));
  add("F3", "A' = 20 MPa: the blocks' pressure falls", fmt::format("blocks ≤ −{:.3g} %", 100 * t.change),
      judge(mid, has_blocks, [&](const RunRecord& r) { return r.blocks_peak_Pa <= (1 - t.change) * r.blocks_start_Pa; },
            blocks_text));
  add("F4", "A' = 2 MPa: the layer keeps a non-zero pressure, lowest at its centre",
      fmt::format("layer centre > {:.3g} % of its start, and below both edge rows", 100 * t.zero),
      judge(small, [&](const RunRecord& r) { return has_centre(r) && finite_all({r.bottom_peak_Pa, r.top_peak_Pa}); },
            [&](const RunRecord& r) {
              return r.centre_peak_Pa > t.zero * r.centre_start_Pa && r.centre_peak_Pa < r.bottom_peak_Pa &&
                     r.centre_peak_Pa < r.top_peak_Pa;
            },
            [&](const RunRecord& r) {
              return centre_text(r) + fmt::format(", edges {:.3g} / {:.3g} MPa", r.bottom_peak_Pa / 1e6, r.top_peak_Pa / 1e6);
            }));
  add("F5", "A' ≤ 2 MPa: the blocks' pressure almost drops to zero at fracture",
      fmt::format("blocks at the peak ≤ {:.3g} % of their start", 100 * t.almost_zero),
      judge(smaller, has_blocks, [&](const RunRecord& r) { return r.blocks_peak_Pa <= t.almost_zero * r.blocks_start_Pa; },
            [&](const RunRecord& r) {
              return fmt::format("A' = {:g} MPa: ", r.a_prime_Pa / 1e6) + blocks_text(r);
            }));
  // F4 and F6 compare the layer's centre row with its edge rows: a thinner layer has no centre row
  // apart from its edges
  const bool thin = std::any_of(runs.begin(), runs.end(), [](const RunRecord& r) { return r.layer_rows < 3; });
  const char* kThin = "a layer of fewer than 3 rows has no centre row apart from its edges";
  if (thin)
    for (Verdict& f : v)
      if (f.id == "F4") {
        f.state = State::untestable;
        f.measured = kThin;
      }
  // F6: three parts, each judged on its own point; the fact holds when all three hold
  auto has_eff = [](const RunRecord& r) { return finite_all({r.eff_centre_Pa, r.eff_bottom_Pa, r.eff_top_Pa}) && r.eff_centre_Pa != 0; };
  const Judged u = judge(large, has_eff, [&](const RunRecord& r) { return edge_spread(r) <= t.uniform; },
                         [](const RunRecord& r) { return fmt::format("2·10⁵: edge−centre {}", pct(edge_spread(r))); });
  const Judged e = judge(mid, has_eff,
                         [&](const RunRecord& r) {
                           const double c = std::abs(r.eff_centre_Pa);
                           return std::abs(r.eff_bottom_Pa) >= (1 + t.edge_excess) * c &&
                                  std::abs(r.eff_top_Pa) >= (1 + t.edge_excess) * c;
                         },
                         [](const RunRecord& r) {
                           const double c = std::abs(r.eff_centre_Pa);
                           return fmt::format("20: edges {:+.2f} / {:+.2f} % over the centre", 100 * (std::abs(r.eff_bottom_Pa) / c - 1),
                                              100 * (std::abs(r.eff_top_Pa) / c - 1));
                         });
  double spread_mid = 0;
  for (const RunRecord* r : mid)
    if (has_eff(*r)) spread_mid = std::max(spread_mid, edge_spread(*r));
  const Judged m = judge(small, has_eff, [&](const RunRecord& r) { return !mid.empty() && edge_spread(r) < spread_mid; },
                         [&](const RunRecord& r) {
                           return fmt::format("2: edge−centre {} (20: {})", pct(edge_spread(r)), pct(spread_mid));
                         });
  Judged f6;
  if (thin) {
    f6.measured = kThin;
  } else if (u.state != State::untestable && e.state != State::untestable && m.state != State::untestable) {
    f6.state = (u.state == State::holds && e.state == State::holds && m.state == State::holds) ? State::holds : State::fails;
    f6.measured = u.measured + "; " + e.measured + "; " + m.measured;
  } else {
    f6.measured = "needs runs at 2·10⁵, 20 and 2 MPa with the pre-peak records";
  }
  add("F6", "σ'_mean uniform at 2·10⁵ MPa, two edge maxima and a central minimum at 20 MPa, more uniform at 2 MPa",
      fmt::format("2·10⁵: edges within {:.3g} %; 20: both edges ≥ +{:.3g} % in modulus; 2: spread below 20's", 100 * t.uniform,
                  100 * t.edge_excess),
      f6);
  return v;
}

std::vector<Verdict> strength_facts(const StrengthInputs& s, const Thresholds& t) {
  std::vector<Verdict> v;
  auto verdict = [](bool ok) { return ok ? State::holds : State::fails; };
  {
    Verdict x{"S1", "plastic branch τc = τ0 (1 + σN/σN0)^q, q ≈ 0.55", "a Fig. 4 study (k = 0, σN varied)",
              fmt::format("q within {:g} % of {:g}", 100 * t.q_within, t.q_paper), State::untestable};
    if (s.q) {
      x.measured = fmt::format("q = {:.3f}", *s.q);
      x.state = verdict(std::abs(*s.q / t.q_paper - 1) <= t.q_within);
    }
    v.push_back(x);
  }
  {
    Verdict x{"S2", "a minimum of τc at A'_crit ≈ 20 MPa", "a Fig. 5 study (A' varied at two rates)",
              "an interior minimum deeper than 3× the rate-to-rate spread", State::untestable};
    if (s.minimum) {
      x.measured = fmt::format("deepest dip {} against a spread of {}", pct(s.dip), pct(s.spread));
      x.state = verdict(*s.minimum);
    }
    v.push_back(x);
  }
  {
    Verdict x{"S3", "normalised curves meet near 10⁵ MPa; the amplitude falls as σN rises", "a Fig. 7a study (σN varied)",
              fmt::format("within {:g} % at 10⁵ MPa, and the amplitude at 2 MPa decreasing in σN", 100 * t.merge_within),
              State::untestable};
    if (s.merge_spread && s.amplitude_falls) {
      x.measured = fmt::format("spread {} at 10⁵ MPa; amplitude {} with σN", pct(*s.merge_spread),
                               *s.amplitude_falls ? "falls" : "does not fall");
      x.state = verdict(*s.merge_spread <= t.merge_within && *s.amplitude_falls);
    }
    v.push_back(x);
  }
  {
    Verdict x{"S4", "(τ0 + τ1) ∝ (L0/L)^0.55 and (τ0 + τ2) ∝ (L0/L)^2, in magnitude", "a Fig. 7b study (L0/L varied)",
              fmt::format("|m| within {:g} % of 0.55 and of 2", 100 * t.exponent_within), State::untestable};
    if (s.m_high && s.m_low) {
      x.measured = fmt::format("|m| = {:.3f} and {:.3f}", std::abs(*s.m_high), std::abs(*s.m_low));
      x.state = verdict(std::abs(std::abs(*s.m_high) / 0.55 - 1) <= t.exponent_within &&
                        std::abs(std::abs(*s.m_low) / 2.0 - 1) <= t.exponent_within);
    }
    v.push_back(x);
  }
  {
    Verdict x{"S5", "held surfaces change only c1, c2 and p", "both surface conditions at k = 0",
              fmt::format("the held and impermeable k = 0 limits within {:g} %", 100 * t.limits_within), State::untestable};
    if (s.held_k0_Pa && s.impermeable_k0_Pa) {
      const double d = *s.held_k0_Pa / *s.impermeable_k0_Pa - 1;
      x.measured = fmt::format("{:.2f} against {:.2f} MPa ({:+.2f} %)", *s.held_k0_Pa / 1e6, *s.impermeable_k0_Pa / 1e6, 100 * d);
      x.state = verdict(std::abs(d) <= t.limits_within);
    }
    v.push_back(x);
  }
  return v;
}

Noise noise_of(const std::vector<RunRecord>& runs) {
  Noise n;
  for (std::size_t i = 0; i < runs.size(); ++i)
    for (std::size_t j = i + 1; j < runs.size(); ++j) {
      const RunRecord &a = runs[i], &b = runs[j];
      const bool same_point = (a.undrained() && b.undrained()) ||
                              (!a.undrained() && !b.undrained() && std::abs(a.a_prime_Pa / b.a_prime_Pa - 1) <= 1e-6);
      if (!same_point || a.rate_1_s == b.rate_1_s) continue;
      if (!finite_all({a.centre_peak_Pa, a.centre_start_Pa, b.centre_peak_Pa, b.centre_start_Pa, a.blocks_peak_Pa,
                       a.blocks_start_Pa, b.blocks_peak_Pa, b.blocks_start_Pa}))
        continue;
      ++n.pairs;
      n.centre_ratio = std::max(n.centre_ratio, std::abs(ratio(a.centre_peak_Pa, a.centre_start_Pa) -
                                                         ratio(b.centre_peak_Pa, b.centre_start_Pa)));
      n.blocks_ratio = std::max(n.blocks_ratio, std::abs(ratio(a.blocks_peak_Pa, a.blocks_start_Pa) -
                                                         ratio(b.blocks_peak_Pa, b.blocks_start_Pa)));
    }
  return n;
}

Thresholds widened(const Thresholds& t, const Noise& n, std::vector<std::string>& reasons) {
  Thresholds w = t;
  if (n.pairs == 0) return w;
  auto widen = [&](double& width, double noise, const char* what) {
    if (width >= noise) return;
    reasons.push_back(fmt::format("{}: {:g} % is below the noise ({:.2g} %), widened to {:.2g} %", what, 100 * width,
                                  100 * noise, 200 * noise));
    width = 2 * noise;
  };
  widen(w.zero, n.centre_ratio, "zero pressure");
  widen(w.change, n.blocks_ratio, "rises / falls");
  widen(w.almost_zero, n.blocks_ratio, "almost zero");
  return w;
}

int Setting::deciding_held() const {
  int k = 0;
  for (const Verdict& f : facts)
    if ((f.id == "F1" || f.id == "F2" || f.id == "F3" || f.id == "F5") && f.state == State::holds) ++k;
  return k;
}

bool Setting::admissible() const { return deciding_held() == 4 && runs > 0 && band_runs == runs; }

Choice choose_h(const std::vector<Setting>& settings) {
  Choice c;
  // the yield stresses scanned; the admissible h are looked for at each
  std::vector<double> yields;
  for (const Setting& s : settings)
    if (std::none_of(yields.begin(), yields.end(), [&](double y) { return std::abs(y - s.yield_Pa) <= 1e-9 * std::abs(y); }))
      yields.push_back(s.yield_Pa);
  for (double y : yields) {
    double lo = INFINITY, hi = -INFINITY;
    for (const Setting& s : settings)
      if (std::abs(s.yield_Pa - y) <= 1e-9 * std::abs(y) && s.admissible()) {
        lo = std::min(lo, s.h_Pa);
        hi = std::max(hi, s.h_Pa);
      }
    if (!std::isfinite(lo)) continue;
    // with several yield stresses admissible, the widest range (in ratio) is taken
    if (c.any_admissible && hi / lo <= c.h_hi_Pa / c.h_lo_Pa) continue;
    c.any_admissible = c.any_setting = true;
    c.h_lo_Pa = lo;
    c.h_hi_Pa = hi;
    c.h_Pa = std::sqrt(lo * hi);
    c.yield_Pa = y;
    c.how = lo == hi ? fmt::format("the one admissible h of the scan (the admissible range lies between its neighbours)")
                     : fmt::format("the geometric middle of the admissible range {:g}–{:g} GPa", lo / 1e9, hi / 1e9);
  }
  if (c.any_admissible) return c;
  const Setting* best = nullptr;
  for (const Setting& s : settings) {
    if (s.runs == 0 || s.band_runs != s.runs) continue;
    const bool tie = best && s.deciding_held() == best->deciding_held();
    if (!best || s.deciding_held() > best->deciding_held() || (tie && s.h_Pa > best->h_Pa) ||
        (tie && s.h_Pa == best->h_Pa && s.yield_Pa > best->yield_Pa))
      best = &s;
  }
  if (best) {
    c.any_setting = true;
    c.h_Pa = best->h_Pa;
    c.yield_Pa = best->yield_Pa;
    c.how = fmt::format("no setting is admissible: of those where every run ends in band fracture, the one with the "
                        "most of F1, F2, F3, F5 holding ({} of 4), ties to the larger h (then the larger Y0)",
                        best->deciding_held());
  }
  return c;
}

}  // namespace hca::fit::facts
