#pragma once
// Collapse analysis for eq. 12: how well do all runs fall onto one logistic curve (eq. 13) when
// X = A_fluid * C_solid, for candidate forms of C_solid? Candidates are ranked by BIC.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fit/fit_law.hpp"
#include "fit/table.hpp"

namespace hca::fit {

struct CollapseOptions {
    std::string y_column = "strength_Pa";
    /// "auto": "eq11" when the table has sigma_min_eq11_Pa, else "none".
    /// "eq11": y = (strength - sigma_min_eq11_Pa) / (solid.compressive_strength - sigma_min_eq11_Pa) (Fig. 2).
    /// "none": y = strength.
    std::string normalize = "auto";
    bool power_law = true;        ///< include the general product of powers
    int n_random_starts = 6;
    std::uint64_t seed = 1;
    bool drop_nonfinite = false;  ///< drop rows with missing/non-positive inputs (warns) instead of failing
};

struct CollapseCandidate {
    std::string name;      ///< "elast_strength" (eq. 12 best reading), "alternative", "power_law"
    std::string formula;   ///< C_solid as text
    FitResult fit;         ///< logistic of y vs X = A_fluid C_solid (law = "collapse:<name>"); fit.x = X
    double rms_norm = 0.0; ///< sqrt(chi2 / (n - n_free)) / (max y - min y): the collapse measure
    double delta_bic = 0.0;///< BIC - best BIC (ranking key)
    std::map<std::string, double> exponents;  ///< C_solid = prod column^exponent (power_law: fitted)
    std::map<std::string, double> exponent_stderr;
    std::map<std::string, double> sigmas_from;  ///< power_law only: max |e - e_reading| / stderr per reading
};

struct CollapseResult {
    std::vector<CollapseCandidate> candidates;  ///< best (lowest BIC) first
    std::string normalization;                  ///< "none" or "eq11"
    std::string y_column;
    std::string a_fluid_source;                 ///< "computed from columns" or "a_fluid_Pa"
    std::vector<double> a_fluid, y;             ///< per used row
    std::vector<std::size_t> rows;
    std::vector<std::string> warnings;
};

/// Column names of the parameter contract used here (parameters.md).
namespace col {
inline constexpr const char* strain_rate = "loading.strain_rate";
inline constexpr const char* viscosity = "fluid.viscosity";
inline constexpr const char* permeability = "solid.permeability";
inline constexpr const char* width = "sample.width";
inline constexpr const char* porosity = "solid.porosity";
inline constexpr const char* young = "solid.young_modulus";
inline constexpr const char* bulk = "solid.bulk_modulus";
inline constexpr const char* grain_bulk = "solid.grain_bulk_modulus";
inline constexpr const char* biot = "solid.biot_coefficient";
inline constexpr const char* b_factor = "solid.pore_pressure_factor";
inline constexpr const char* sigma_c = "solid.compressive_strength";
inline constexpr const char* a_fluid = "a_fluid_Pa";
inline constexpr const char* sigma_min_eq11 = "sigma_min_eq11_Pa";
}  // namespace col

/// Run the collapse analysis. Throws FitError naming missing columns / bad rows.
CollapseResult collapse(const Table& table, const CollapseOptions& options = {});

nlohmann::json to_json(const CollapseResult& result);
std::string format_table(const CollapseResult& result);

}  // namespace hca::fit
