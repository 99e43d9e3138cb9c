#pragma once
// The paper's shear facts (spec model.md sec. 11d; the paper's sec. 4) and their verdict rules
// (docs/results.md, "Verdict rules"), on plain numbers: the pressure facts F1-F6 from each run's
// records (engine/protocols/shear.hpp), the strength facts S1-S5 from the numbers `hca report`'s
// shear sections compute, the noise measure (a point at two rates) and the rule that picks the
// interface hardening h from F1, F2, F3 and F5 over a scan of settings.
//
// Pressures are absolute (the engine floors them at P >= 0 absolute); sigma'_mean is tension
// positive. A fact is judged on every run at its points and holds only if it holds on all; with no
// run at its points, or a run without the records, it is "not testable here".
#include <optional>
#include <string>
#include <vector>

namespace hca::fit::facts {

// One shear run's records (NaN where the run has none, e.g. a store older than hca-model-3).
struct RunRecord {
  std::string run_id;
  double a_prime_Pa = 0;     // A' = eta eps_dot L^2 / (4k); NaN for k = 0
  double rate_1_s = 0;
  // the layer's centre row at the start of stage 2 and at the peak; its edge rows at the peak
  double centre_start_Pa = 0, centre_peak_Pa = 0, bottom_peak_Pa = 0, top_peak_Pa = 0;
  double blocks_start_Pa = 0, blocks_peak_Pa = 0;  // the blocks' mean pore pressure
  // sigma'_mean of the centre and edge rows at 0.96 of the peak strain
  double eff_centre_Pa = 0, eff_bottom_Pa = 0, eff_top_Pa = 0;
  int layer_rows = 3;  // F4 and F6 compare the centre row with the edge rows: at least 3
  bool undrained() const;
};

// The rules' thresholds (docs/results.md); each a fraction.
struct Thresholds {
  double zero = 0.05;         // "zero pressure": at most this of the stage-2 start
  double change = 0.02;       // "rises" / "falls": at least this relative change
  double almost_zero = 0.10;  // "almost zero" (F5)
  double uniform = 0.02;      // F6 "uniform": edge rows within this of the centre row
  double edge_excess = 0.05;  // F6 "two edge maxima": both edges exceed the centre by this, in modulus
  double q_paper = 0.55, q_within = 0.20;  // S1
  double merge_within = 0.02;              // S3
  double exponent_within = 0.30;           // S4 (magnitudes 0.55 and 2)
  double limits_within = 0.01;             // S5
};

enum class State { holds, fails, untestable };
const char* state_text(State s);  // "holds", "fails", "not testable here"

struct Verdict {
  std::string id;         // "F1", ..., "S5"
  std::string paper;      // the paper's words, in short
  std::string measured;   // the measured numbers
  std::string threshold;  // the rule
  State state = State::untestable;
};

// The points of the rules: A' within 1 % of a value; "smaller A'" is A' <= 2 MPa (1 % slack).
bool at_a_prime(const RunRecord& r, double a_Pa);

// F1, F2, F3, F4, F5, F6, in that order.
std::vector<Verdict> pressure_facts(const std::vector<RunRecord>& runs, const Thresholds& t = {});

// The numbers the strength facts read (absent: not testable here).
struct StrengthInputs {
  std::optional<double> q;                      // S1: eq. 14's q on Fig. 4's plastic branch
  std::optional<bool> minimum;                  // S2: an interior minimum deeper than 3x the spread
  double dip = 0, spread = 0;                   //     its depth and the rate-to-rate spread (fractions)
  std::optional<double> merge_spread;           // S3: the normalised curves' spread at ~1e5 MPa
  std::optional<bool> amplitude_falls;          //     the amplitude at 2 MPa falls as sigma_N rises
  std::optional<double> m_high, m_low;          // S4: fitted exponents of tau0+tau1, tau0+tau2 in L0/L
  std::optional<double> held_k0_Pa, impermeable_k0_Pa;  // S5: the two k = 0 limits
};
// S1, S2, S3, S4, S5, in that order.
std::vector<Verdict> strength_facts(const StrengthInputs& s, const Thresholds& t = {});

// The noise measure: over the pairs of runs at one point (the same A', or both k = 0) and two
// rates, the largest difference of each ratio the rules compare (centre peak / start, blocks
// peak / start). `pairs` = 0: no such pair.
struct Noise {
  int pairs = 0;
  double centre_ratio = 0, blocks_ratio = 0;
};
Noise noise_of(const std::vector<RunRecord>& runs);
// The thresholds widened once where the noise cannot tell them apart (each width below the noise:
// twice the noise), with the reasons.
Thresholds widened(const Thresholds& t, const Noise& n, std::vector<std::string>& reasons);

// One setting of a scan (h, and the yield stress when it is scanned too) and what held there.
struct Setting {
  double h_Pa = 0, yield_Pa = 0;
  int runs = 0, band_runs = 0;  // every run at the setting, those that ended in band fracture
  std::vector<Verdict> facts;   // pressure_facts at the setting
  int deciding_held() const;    // how many of F1, F2, F3, F5 hold
  bool admissible() const;      // all four hold and every run ended in band fracture
};
// The rule of docs/results.md: the geometric middle of the admissible h (over one yield stress);
// with none admissible, the band-fracture setting with the most of the four holding, ties to the
// larger h, then to the larger Y0.
struct Choice {
  bool any_admissible = false, any_setting = false;
  double h_lo_Pa = 0, h_hi_Pa = 0;  // the admissible range (any_admissible)
  double h_Pa = 0, yield_Pa = 0;    // the choice
  std::string how;                  // the rule's words for this choice
};
Choice choose_h(const std::vector<Setting>& settings);

}  // namespace hca::fit::facts
