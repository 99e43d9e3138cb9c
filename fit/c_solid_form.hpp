#pragma once
// Which C_solid collapses the data (eq. 12, Fig. 2)? Forms of C_solid are ranked by how well all
// runs of several materials fall onto one eq. 13 in X = A_fluid C_solid / B0 (B0 = 1 Pa^1/2):
//   * the two seed readings of eq. 12 (model.md sec. 8, fit/collapse.cpp), exponents fixed;
//   * a data-driven product of powers C_solid = prod q_i^e_i over q = E, K, a, K_fl, phi0, sigma_c, b
//     with the exponents fitted (with errors) under the dimensional constraint that X is
//     dimensionless: the stress exponents sum to -1/2, e_sigma_c = -1/2 - e_E - e_K - e_K_fl.
// The free form contains both readings, so it always wins in sample: the ranking is by BIC and by
// the residual on held-out materials (k-fold cross-validation with whole materials held out).
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fit/fit_law.hpp"
#include "fit/table.hpp"

namespace hca::fit {

struct CSolidFormOptions {
    std::string y_column = "strength_Pa";
    /// "eq11": y = (sigma - sigma_min_eq11)/(sigma_c - sigma_min_eq11) (Fig. 2 as printed);
    /// "plateaus": y = (sigma - sigma at the material's largest A)/(sigma at its smallest A - that),
    /// each material normalised by its own measured plateaus.
    std::string normalize = "eq11";
    int folds = 5;                ///< cross-validation folds over materials (at most the number of materials)
    int n_random_starts = 4;
    std::uint64_t seed = 1;       ///< random starts and the assignment of materials to folds
    bool drop_nonfinite = false;
};

struct CSolidForm {
    std::string name;             ///< "elast_strength", "alternative", "power_law"
    std::string formula;
    bool fitted_exponents = false;
    std::map<std::string, double> exponents;        ///< q -> e (the paper's K = 3 K_b, as the engine)
    std::map<std::string, double> exponent_stderr;  ///< fitted form only (e_sigma_c from the covariance)
    FitResult fit;                ///< eq. 13 of y against X on all rows (x = X, dimensionless)
    double rms = 0.0;             ///< in-sample sqrt(chi2/(n - k)) in units of y
    double cv_rms = 0.0;          ///< held-out sqrt(mean r^2) in units of y (k-fold over materials)
    double bic = 0.0, delta_bic = 0.0;
    int rank_cv = 0, rank_bic = 0;
};

struct CSolidFormResult {
    std::vector<CSolidForm> forms;  ///< sorted by cv_rms (best first)
    std::string normalization, y_column;
    std::size_t n_points = 0, n_materials = 0;
    int folds = 0;
    std::vector<double> a_fluid, y;  ///< per used row
    std::vector<std::size_t> rows;   ///< table row of each used point
    std::vector<int> material;       ///< material index of each used point
    std::vector<std::string> warnings;
};

/// Columns: those of collapse() (fit/collapse.hpp) plus fluid.bulk_modulus. Throws FitError naming
/// missing columns and bad rows (file:line).
CSolidFormResult rank_c_solid_forms(const Table& table, const CSolidFormOptions& options = {});

nlohmann::json to_json(const CSolidFormResult& result);
std::string format_table(const CSolidFormResult& result);

}  // namespace hca::fit
