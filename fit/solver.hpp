#pragma once
// Generic bounded nonlinear least squares used by every law and by the collapse analysis:
// NLopt DIRECT-L global stage, then several GSL trust-region (Levenberg-Marquardt) polishes,
// Jacobian covariance, quality figures, optional case-resampling bootstrap.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace hca::fit {

/// How a parameter is represented internally. Log: the optimizer works on log10(value)
/// (value > 0, for parameters spanning decades); Linear: on value / scale.
enum class Scale { Linear, Log };

/// What "unconstrained" means for a parameter (see docs/fit.md): Level = same units as y
/// (stderr compared with the y range), Exponent = dimensionless (stderr compared with |value|, at
/// least 1), Log parameters are judged in decades whatever their kind.
enum class Kind { Level, Exponent, Other };

struct ParamSpec {
    std::string name;    ///< JSON name, e.g. "sigma_min"
    std::string unit;    ///< SI unit for tables and plots, e.g. "Pa"
    Scale scale = Scale::Linear;
    Kind kind = Kind::Other;
    double lo = 0.0, hi = 1.0;  ///< bounds (natural units); Log needs 0 < lo
    double value = 0.0;         ///< start guess, or the value when fixed
    bool fixed = false;
};

struct Problem {
    std::vector<ParamSpec> params;  ///< full parameter vector, fixed ones included
    std::vector<double> y;          ///< observations
    std::vector<double> sigma;      ///< per-point standard deviations; empty = unweighted
    /// Model values at all points for the full natural parameter vector theta.
    std::function<void(const double* theta, double* yhat)> model;
    /// Additional start points (full natural vectors) besides params[].value.
    std::vector<std::vector<double>> extra_starts;
};

struct SolveOptions {
    int n_random_starts = 6;      ///< seeded uniform random starts inside the bounds
    std::uint64_t seed = 1;       ///< seeds the random starts
    int global_maxeval = 0;       ///< DIRECT-L evaluations; 0 = automatic
    int bootstrap = 0;            ///< number of case-resampling bootstrap refits; 0 = none
    std::uint64_t bootstrap_seed = 1;
    double unconstrained_p_value = 0.01;  ///< F-test p-value above which y is "indistinguishable from noise"
};

struct StartRecord {
    std::string origin;          ///< "global", "guess", "extra", "random"
    std::vector<double> theta;   ///< full natural vector after polish
    double chi2 = 0.0;
    int status = 0;              ///< GSL status of the polish
};

struct BootstrapParam {
    double lo = 0.0, hi = 0.0;   ///< 2.5 % and 97.5 % percentiles
    double std = 0.0;
};

struct Solution {
    std::vector<double> theta;           ///< full natural vector
    std::vector<double> stderr_;         ///< natural units; NaN for fixed, inf if undetermined
    std::vector<bool> at_bound;
    std::vector<std::size_t> free_index; ///< indices of the free parameters
    std::vector<std::vector<double>> correlation;  ///< free x free
    double chi2 = 0.0, reduced_chi2 = 0.0, r2 = 0.0, aic = 0.0, bic = 0.0;
    double f_test_p = 0.0;               ///< p-value of "a constant fits as well"
    std::size_t n_points = 0, n_free = 0;
    bool weighted = false, covariance_scaled = false;
    std::vector<double> yhat, residuals; ///< residuals = y - yhat (unweighted)
    std::vector<StartRecord> starts;
    std::size_t n_at_best = 0;           ///< starts statistically indistinguishable from the best
    int global_evaluations = 0;
    double global_chi2 = 0.0;
    int bootstrap_n = 0, bootstrap_failed = 0;
    std::vector<BootstrapParam> bootstrap;  ///< per parameter (full vector); empty if none
    std::vector<std::vector<double>> bootstrap_theta;  ///< each replicate's full natural vector (derived quantities)
    bool constrained = true;
    std::vector<std::string> warnings;
};

/// Solve the problem. Throws FitError for too few points, bad bounds or non-finite data.
Solution solve(const Problem& problem, const SolveOptions& options);

}  // namespace hca::fit
