#pragma once
// Shared pieces of the shear sections of `hca report` (app/report_shear.cpp: Fig. 4 and Fig. 5/6;
// app/report_shear_fig7.cpp: Fig. 7): the stored runs of a shear study as rows with their curve
// keys, eq. 15 fits with bootstrap replicates and the identifiability rule, and the continuum limit
// of ../shared/spec/model.md sec. 11c.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/report.hpp"
#include "fit/eq15.hpp"
#include "fit/fit_law.hpp"

namespace hca::cli::shear {

// One stored run of the shear scene (status ok), with the resolved scene values the report needs.
struct Row {
  std::size_t table_row = 0;  // row of ReportContext::table
  long long point = 0;
  std::string run_id;
  double sigma_n_Pa = 0, rate_1_s = 0;
  double a_prime_Pa = 0;          // A' = eta eps_dot L^2 / (4 k); NaN for k = 0
  bool undrained = false;         // k = 0: the impermeable limit
  double width_fraction = 0;      // L0/L = layer rows / row spacings (rounded as the engine does)
  int layer_rows = 0, spacings = 0;
  double height_m = 0;            // L
  std::string boundary;           // fluid boundary of the surfaces: "impermeable" or "held"
  double hardening_Pa = 0, yield_Pa = 0, b = 0;  // the layer's h, Y0 and b
  std::string rule;               // fluid.pore_volume_rule
  double tau_Pa = 0, first_Pa = 0, strain_at_peak = 0;
};

bool is_shear_study(const ReportContext& c);
std::vector<Row> rows_of(const ReportContext& c);
// Whether the rows share one interface (h and Y0): the figure sections draw one, the fact section
// (app/report_shear_facts.cpp) compares several.
bool one_interface(const std::vector<Row>& rows);

// The distinct values of a member over rows (sorted, to 1e-9 relative).
std::vector<double> levels(const std::vector<Row>& rows, double Row::*member);
bool same(double a, double b);

// A curve: rows of equal (sigma_N, L0/L, boundary, rate) with k > 0, sorted by A', and the
// undrained run of the same keys (nullptr when the study has none).
struct Curve {
  double sigma_n_Pa = 0, rate_1_s = 0, width_fraction = 0;
  std::string boundary;
  std::vector<const Row*> points;
  const Row* undrained = nullptr;
  std::string label() const;
};
std::vector<Curve> curves_of(const std::vector<Row>& rows);

// Eq. 15 on one curve (fit/eq15.hpp) and its parameters as a Markdown table.
using Derived = fit::Derived;
using Eq15 = fit::Eq15Fit;
Eq15 fit_eq15(const Curve& curve, int bootstrap);
// The fit the identifiability rule selects (f.used): the six-parameter fit, or the one with tau2 = 0.
const fit::FitResult& eq15_used(const Eq15& f);
// tau_c of the selected fit at each A'.
std::vector<double> eq15_curve(const Eq15& f, const std::vector<double>& a_prime);
std::string eq15_table(const Eq15& f);

// The line a figure draws for a curve's eq. 15 fit: the selected fit on a log grid of n points over
// the curve's A' range, checked against the curve's points (fit/drawn_line.hpp): `drawn` when,
// between neighbouring points, it stays within the fit's residual scale of their band. A line that
// does not is left out of the figure, and the section says why (fit_line_note). `record` goes to
// report.json "drawn_fits" with the points and the line, so that a test can check it independently.
struct FitLine {
  std::vector<double> a_Pa, tau_Pa;
  double excursion_Pa = 0, scale_Pa = 0, at_a_Pa = 0;
  std::string used;
  bool drawn = false;
  nlohmann::json record;
};
FitLine fit_line(const Eq15& f, const Curve& curve, int n);
std::string fit_line_note(const FitLine& l);  // "" when drawn

// tau_c of the continuum limit (model.md 11c items 16-18, h = 2 GPa, biot rule, b = 1) at sigma_N
// (Fig. 4, k = 0) or at A' (Fig. 5a, sigma_N = 41.7 MPa, L0/L = 0.052); NaN where it gives none.
struct ContinuumPoint {
  double x, tau_Pa;
};
const std::vector<ContinuumPoint>& continuum_fig4();
const std::vector<ContinuumPoint>& continuum_fig5();

// Figure helpers (scripts/report_figures.py specs): a series scaled by sx, sy; ten colours.
nlohmann::json series(const std::vector<double>& x, const std::vector<double>& y, double sx, double sy,
                      const std::string& label, const std::string& style, const std::string& color = "");
extern const char* const kColors[10];

}  // namespace hca::cli::shear
