#include "fit/collapse.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <fmt/format.h>

#include "fit/error.hpp"
#include "fit/laws.hpp"
#include "hca/laws_common/c_solid.hpp"

namespace hca::fit {
namespace {

// The six material inputs of C_solid, in this order everywhere: E, a, phi0, K, b, sigma_c.
constexpr std::size_t kNz = 6;
const std::array<const char*, kNz> kZName = {"young_modulus", "biot", "porosity", "bulk_modulus",
                                             "pore_pressure_factor", "compressive_strength"};

struct Reading {
    const char* name;
    const char* formula;
    std::array<double, kNz> e;
};
// eq. 12, best reading: C_elast = E a phi0^(2/3) / K, C_strength = b / sqrt(sigma_c)           [Pa^-1/2]
// eq. 12, alternative:  C_elast = E^2 a / (phi0 K^3), C_strength = b sqrt(sigma_c)             [Pa^-1/2]
// K is the paper's modulus, 3 x the true bulk modulus (laws-common/hca/laws_common/c_solid.hpp: one
// convention for the engine's c_solid_* outcomes and this fitter).
const std::array<Reading, 2> kReadings = {{
    {"elast_strength", "E a phi0^(2/3) / K * b / sqrt(sigma_c)", {1.0, 1.0, 2.0 / 3.0, -1.0, 1.0, -0.5}},
    {"alternative", "E^2 a / (phi0 K^3) * b sqrt(sigma_c)", {2.0, 1.0, -1.0, -3.0, 1.0, 0.5}},
}};

// y = sigma_min + (sigma_max - sigma_min) / (1 + exp(p (lnX - ln x0))), lnX precomputed (eq. 13 in log form)
inline double logistic_ln(double lnx, const double* th) {
    return th[0] + (th[1] - th[0]) / (1.0 + std::exp(th[3] * (lnx - std::log(th[2]))));
}

double y_range(const std::vector<double>& y) {
    const auto [a, b] = std::minmax_element(y.begin(), y.end());
    return *b - *a;
}

}  // namespace

CollapseResult collapse(const Table& t, const CollapseOptions& o) {
    CollapseResult R;
    R.y_column = o.y_column;
    // ---- columns ----
    const std::vector<const char*> a_cols = {col::strain_rate, col::viscosity, col::porosity, col::width,
                                             col::permeability};
    bool a_computed = true;
    for (const char* c : a_cols) a_computed = a_computed && t.has(c);
    std::vector<std::string> missing;
    if (!a_computed && !t.has(col::a_fluid))
        for (const char* c : a_cols)
            if (!t.has(c)) missing.emplace_back(c);
    for (const char* c : {col::young, col::bulk, col::porosity, col::b_factor, col::sigma_c})
        if (!t.has(c) && std::find(missing.begin(), missing.end(), c) == missing.end()) missing.emplace_back(c);
    if (!t.has(col::biot) && !t.has(col::grain_bulk))
        missing.push_back(std::string(col::grain_bulk) + " (or " + col::biot + ")");
    if (!t.has(o.y_column)) missing.push_back(o.y_column);
    std::string norm = o.normalize;
    if (norm == "auto") norm = t.has(col::sigma_min_eq11) ? "eq11" : "none";
    if (norm != "none" && norm != "eq11")
        throw FitError(fmt::format("collapse: unknown normalization '{}'; known: auto, none, eq11", o.normalize));
    if (norm == "eq11" && !t.has(col::sigma_min_eq11)) missing.emplace_back(col::sigma_min_eq11);
    if (!missing.empty())
        throw FitError(fmt::format("{}: collapse needs column(s) {}; columns present: {}",
                                   t.source.empty() ? "table" : t.source, fmt::join(missing, ", "), t.column_list()));
    R.normalization = norm;
    R.a_fluid_source = a_computed ? "computed from columns" : col::a_fluid;
    if (!a_computed)
        R.warnings.emplace_back("A_fluid taken from column a_fluid_Pa (physical columns for eps_dot eta phi0 W^2/(4k) "
                                "incomplete)");

    auto get = [&](const char* c) { return t.column(c); };
    const auto E = get(col::young), K = get(col::bulk), phi = get(col::porosity), b = get(col::b_factor),
               sc = get(col::sigma_c), sig = get(o.y_column.c_str());
    std::vector<double> a;
    if (t.has(col::biot)) a = get(col::biot);
    else {
        const auto Ks = get(col::grain_bulk);
        for (std::size_t i = 0; i < K.size(); ++i) a.push_back(1.0 - K[i] / Ks[i]);  // a = 1 - K / K_s
    }
    std::vector<double> A;
    if (a_computed) {
        const auto ed = get(col::strain_rate), eta = get(col::viscosity), W = get(col::width),
                   k = get(col::permeability);
        for (std::size_t i = 0; i < ed.size(); ++i) A.push_back(ed[i] * eta[i] * phi[i] * W[i] * W[i] / (4.0 * k[i]));
    } else A = get(col::a_fluid);
    std::vector<double> smin;
    if (norm == "eq11") smin = get(col::sigma_min_eq11);

    // ---- rows ----
    std::vector<std::array<double, kNz>> lnz;
    std::vector<double> lnA;
    std::size_t dropped = 0, invalid = 0;
    for (std::size_t i = 0; i < t.rows.size(); ++i) {
        if (t.left_out_as_invalid(i, {o.y_column})) {
            ++invalid;
            continue;
        }
        const std::array<double, kNz> z = {E[i], a[i], phi[i], law::CSolid::seed_bulk_modulus(K[i]),
                                            b[i], sc[i]};
        std::string bad;
        for (std::size_t j = 0; j < kNz && bad.empty(); ++j)
            if (!(std::isfinite(z[j]) && z[j] > 0.0))
                bad = fmt::format("{} = {} must be a positive finite number", kZName[j], z[j]);
        if (bad.empty() && !(std::isfinite(A[i]) && A[i] > 0.0))
            bad = fmt::format("A_fluid = {} must be a positive finite number (check eps_dot, eta, phi0, W, k)", A[i]);
        double y = sig[i];
        if (bad.empty() && norm == "eq11") {
            y = (sig[i] - smin[i]) / (sc[i] - smin[i]);
            if (!std::isfinite(y)) bad = "normalized strength (eq11) is not finite";
        }
        if (bad.empty() && !std::isfinite(y)) bad = fmt::format("{} is not a finite number", o.y_column);
        if (!bad.empty()) {
            if (!o.drop_nonfinite) throw FitError(fmt::format("{}: {}", t.where(i), bad));
            ++dropped;
            continue;
        }
        std::array<double, kNz> l{};
        for (std::size_t j = 0; j < kNz; ++j) l[j] = std::log(z[j]);
        lnz.push_back(l);
        lnA.push_back(std::log(A[i]));
        R.a_fluid.push_back(A[i]);
        R.y.push_back(y);
        R.rows.push_back(i);
    }
    if (dropped) R.warnings.push_back(fmt::format("{} rows dropped (missing or non-positive inputs)", dropped));
    if (invalid) R.warnings.push_back(outside_validity_warning(invalid, {o.y_column}));
    const std::size_t n = lnA.size();
    if (n < 5)
        throw FitError(fmt::format("collapse: too few points: {} usable runs (need at least 5){}", n,
                                   invalid ? fmt::format("; {} more were left out as beyond the model's measured validity "
                                                         "(--include-outside-validity keeps them)", invalid)
                                           : std::string()));
    const double yr = y_range(R.y);

    SolveOptions so;
    so.n_random_starts = o.n_random_starts;
    so.seed = o.seed;

    auto finish = [&](CollapseCandidate& c, const Problem& pb, const Solution& s, std::vector<double> X) {
        c.fit = make_result("collapse:" + c.name, pb, s, o.seed);
        c.fit.x = std::move(X);
        c.fit.rows = R.rows;
        c.fit.x_column = "A_fluid*C_solid";
        c.fit.y_column = norm == "eq11" ? "(" + o.y_column + " - sigma_min_eq11)/(sigma_c - sigma_min_eq11)" : o.y_column;
        const bool pl = c.name == "power_law";
        c.fit.x_label = pl ? "A_fluid prod (z/zbar)^e [Pa]" : "A_fluid C_solid [Pa^1/2]";
        for (auto& p : c.fit.params)
            if (p.name == "x0") p.unit = pl ? "Pa" : "Pa^1/2";
        c.fit.y_label = norm == "eq11" ? "(sigma - sigma_min)/(sigma_c - sigma_min) [-]"
                                       : (o.y_column == "strength_Pa" ? std::string("strength") : o.y_column) + " [Pa]";
        c.rms_norm = std::sqrt(s.chi2 / static_cast<double>(n - s.n_free)) / yr;
    };

    // ---- fixed readings of eq. 12 ----
    for (const Reading& rd : kReadings) {
        CollapseCandidate c;
        c.name = rd.name;
        c.formula = rd.formula;
        std::vector<double> lnX(n), X(n);
        for (std::size_t i = 0; i < n; ++i) {
            lnX[i] = lnA[i];
            for (std::size_t j = 0; j < kNz; ++j) lnX[i] += rd.e[j] * lnz[i][j];
            X[i] = std::exp(lnX[i]);
        }
        for (std::size_t j = 0; j < kNz; ++j) c.exponents[kZName[j]] = rd.e[j];
        Problem pb;
        pb.params = Logistic::specs(X, R.y);
        pb.y = R.y;
        pb.model = [lnX](const double* th, double* out) {
            for (std::size_t i = 0; i < lnX.size(); ++i) out[i] = logistic_ln(lnX[i], th);
        };
        const Solution s = solve(pb, so);
        finish(c, pb, s, X);
        R.candidates.push_back(std::move(c));
    }

    // ---- general product of powers: X = A prod (z_j / zbar_j)^e_j, zbar = geometric mean over runs ----
    if (o.power_law) {
        CollapseCandidate c;
        c.name = "power_law";
        c.formula = "prod (z/zbar)^e over E, a, phi0, K, b, sigma_c (zbar: geometric mean over the runs; x0 refers "
                    "to this centred X)";
        std::array<double, kNz> m{}, spread{};
        for (std::size_t j = 0; j < kNz; ++j) {
            for (std::size_t i = 0; i < n; ++i) m[j] += lnz[i][j];
            m[j] /= static_cast<double>(n);
            for (std::size_t i = 0; i < n; ++i) spread[j] = std::max(spread[j], std::abs(lnz[i][j] - m[j]));
        }
        constexpr double emax = 4.0;
        double S = 0.0;
        for (std::size_t j = 0; j < kNz; ++j) S += emax * spread[j];
        const auto [amin, amax] = std::minmax_element(lnA.begin(), lnA.end());
        Problem pb;
        {
            std::vector<double> Aexp(n);
            for (std::size_t i = 0; i < n; ++i) Aexp[i] = std::exp(lnA[i]);
            pb.params = Logistic::specs(Aexp, R.y);
        }
        pb.params[2].lo = std::exp(*amin - S - std::log(1e3));
        pb.params[2].hi = std::exp(*amax + S + std::log(1e3));
        for (std::size_t j = 0; j < kNz; ++j) {
            ParamSpec e{"e_" + std::string(kZName[j]), "1", Scale::Linear, Kind::Exponent, -emax, emax, 0.0, false};
            if (spread[j] < 1e-9) {
                e.fixed = true;
                R.warnings.push_back(fmt::format("power_law: {} does not vary over the runs; its exponent is not "
                                                 "determined and is fixed at 0", kZName[j]));
            }
            pb.params.push_back(e);
        }
        // starts: each fitted reading (x0 moved to the centred X), and all exponents 0
        for (std::size_t r = 0; r < kReadings.size(); ++r) {
            std::vector<double> th;
            for (const auto& p : R.candidates[r].fit.params) th.push_back(p.value);
            double shift = 0.0;
            for (std::size_t j = 0; j < kNz; ++j) shift += kReadings[r].e[j] * m[j];
            th[2] = std::clamp(std::exp(std::log(th[2]) - shift), pb.params[2].lo, pb.params[2].hi);
            for (std::size_t j = 0; j < kNz; ++j) th.push_back(pb.params[4 + j].fixed ? 0.0 : kReadings[r].e[j]);
            pb.extra_starts.push_back(th);
        }
        pb.y = R.y;
        std::vector<std::array<double, kNz>> dz(n);
        for (std::size_t i = 0; i < n; ++i)
            for (std::size_t j = 0; j < kNz; ++j) dz[i][j] = lnz[i][j] - m[j];
        pb.model = [lnA, dz](const double* th, double* out) {
            for (std::size_t i = 0; i < lnA.size(); ++i) {
                double l = lnA[i];
                for (std::size_t j = 0; j < kNz; ++j) l += th[4 + j] * dz[i][j];
                out[i] = logistic_ln(l, th);
            }
        };
        const Solution s = solve(pb, so);
        std::vector<double> X(n);
        for (std::size_t i = 0; i < n; ++i) {
            double l = lnA[i];
            for (std::size_t j = 0; j < kNz; ++j) l += s.theta[4 + j] * dz[i][j];
            X[i] = std::exp(l);
        }
        finish(c, pb, s, X);
        for (std::size_t j = 0; j < kNz; ++j) {
            c.exponents[kZName[j]] = s.theta[4 + j];
            c.exponent_stderr[kZName[j]] = s.stderr_[4 + j];
        }
        for (const Reading& rd : kReadings) {
            double worst = 0.0;
            for (std::size_t j = 0; j < kNz; ++j) {
                if (pb.params[4 + j].fixed) continue;
                worst = std::max(worst, std::abs(s.theta[4 + j] - rd.e[j]) / s.stderr_[4 + j]);
            }
            c.sigmas_from[rd.name] = worst;
        }
        R.candidates.push_back(std::move(c));
    }

    // ---- rank by BIC (penalises the power law's extra exponents) ----
    std::stable_sort(R.candidates.begin(), R.candidates.end(), [](const auto& x, const auto& y) {
        return x.fit.quality.bic < y.fit.quality.bic;
    });
    for (auto& c : R.candidates) c.delta_bic = c.fit.quality.bic - R.candidates.front().fit.quality.bic;
    return R;
}

}  // namespace hca::fit
