#pragma once
// Public entry point for fitting one law to a Table: fit_law(), its options and its result.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "fit/solver.hpp"
#include "fit/table.hpp"

namespace hca::fit {

struct FitOptions {
    std::string x_column;      ///< empty = the law's default (logistic: a_fluid_Pa, ...)
    std::string y_column;      ///< empty = strength_Pa
    std::string sigma_column;  ///< empty = unweighted (covariance scaled by reduced chi2)
    std::map<std::string, double> fixed;                       ///< name -> value
    std::map<std::string, std::pair<double, double>> bounds;   ///< name -> [lo, hi]
    int n_random_starts = 6;
    std::uint64_t seed = 1;
    int bootstrap = 0;
    std::uint64_t bootstrap_seed = 1;  ///< CLI: --seed sets both seeds
    bool drop_nonfinite = false;       ///< drop rows whose x/y/sigma are not finite (warns) instead of failing
};

struct ParamResult {
    std::string name, unit;
    double value = 0.0;
    double std_error = 0.0;   ///< natural units (delta method for log-space parameters); NaN if fixed
    bool fixed = false, at_bound = false, log_space = false;
    double lo = 0.0, hi = 0.0;
    std::optional<BootstrapParam> bootstrap;
};

struct Quality {
    double r2 = 0.0, chi2 = 0.0, reduced_chi2 = 0.0, aic = 0.0, bic = 0.0, f_test_p = 0.0;
    std::size_t n_points = 0, n_free = 0;
    bool weighted = false, covariance_scaled = false;
};

struct StartsSummary {
    std::size_t n = 0, n_at_best = 0;
    int global_evaluations = 0;
    double global_chi2 = 0.0, chi2_best = 0.0, chi2_median = 0.0, chi2_worst = 0.0;
    std::uint64_t seed = 1;
    std::map<std::string, std::pair<double, double>> spread;  ///< free param -> [min, max] over starts at best
    std::vector<std::pair<std::string, double>> each;         ///< (origin, chi2) per start
};

struct FitResult {
    std::string law;                        ///< "logistic", ... or "collapse:<candidate>"
    std::string x_column, y_column, sigma_column;
    std::string x_label, y_label;
    std::vector<ParamResult> params;        ///< the law's parameters in order
    Quality quality;
    std::vector<std::string> free_names;
    std::vector<std::vector<double>> correlation;  ///< free x free
    StartsSummary starts;
    bool constrained = true;
    std::vector<std::string> warnings;
    int bootstrap_n = 0;
    std::vector<std::vector<double>> bootstrap_theta;  ///< each replicate's parameters (order of params)
    std::vector<double> x, y, yfit, residuals;     ///< the points used (residuals = y - yfit)
    std::vector<std::size_t> rows;                  ///< table row of each point
    [[nodiscard]] const ParamResult& param(const std::string& name) const;  ///< throws FitError
};

/// Fit `law` ("logistic", "dilatancy", "shear") to columns of `table`. Throws FitError on bad input.
/// For "collapse" use collapse() (fit/collapse.hpp).
FitResult fit_law(const std::string& law, const Table& table, const FitOptions& options = {});

/// Evaluate a fitted law (by result.law) at x.
std::vector<double> evaluate(const FitResult& result, const std::vector<double>& x);

/// Build a FitResult from a solved problem (shared by fit_law and collapse).
FitResult make_result(const std::string& law, const Problem& problem, const Solution& s, std::uint64_t seed);

}  // namespace hca::fit
