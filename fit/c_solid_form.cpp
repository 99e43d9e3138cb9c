// Ranking forms of C_solid by held-out residual and BIC (fit/c_solid_form.hpp, docs/fit.md).
#include "fit/c_solid_form.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>
#include <random>

#include <fmt/format.h>

#include "fit/collapse.hpp"
#include "fit/error.hpp"
#include "fit/laws.hpp"
#include "fit/report.hpp"
#include "hca/laws_common/c_solid.hpp"

namespace hca::fit {
namespace {

// The seven quantities q of C_solid, in this order everywhere; the first four are stresses (Pa).
constexpr std::size_t kNq = 7;
constexpr std::size_t kNstress = 4;
const std::array<const char*, kNq> kQ = {"young_modulus", "bulk_modulus",   "fluid_bulk_modulus", "compressive_strength",
                                         "biot",          "porosity",       "pore_pressure_factor"};
constexpr std::size_t kSigmaC = 3;
constexpr const char* kFluidBulk = "fluid.bulk_modulus";

struct Seed {
    const char* name;
    const char* formula;
    std::array<double, kNq> e;
};
// eq. 12 as read in model.md sec. 8 (K = the paper's modulus, 3 x the true bulk modulus):
//   best reading:  C_solid = E a phi0^(2/3) / K * b / sqrt(sigma_c)      stress exponents 1 - 1 - 1/2 = -1/2
//   alternative:   C_solid = E^2 a / (phi0 K^3) * b sqrt(sigma_c)        stress exponents 2 - 3 + 1/2 = -1/2
const std::array<Seed, 2> kSeeds = {{
    {"elast_strength", "E a phi0^(2/3) / K * b / sqrt(sigma_c)", {1.0, -1.0, 0.0, -0.5, 1.0, 2.0 / 3.0, 1.0}},
    {"alternative", "E^2 a / (phi0 K^3) * b sqrt(sigma_c)", {2.0, -3.0, 0.0, 0.5, 1.0, -1.0, 1.0}},
}};
constexpr double kEmax = 4.0;  // bounds of a fitted exponent

// eq. 13 in log form: y = sigma_min + (sigma_max - sigma_min) / (1 + exp(p (ln X - ln x0)))
inline double logistic_ln(double lnx, const double* th) {
    return th[0] + (th[1] - th[0]) / (1.0 + std::exp(th[3] * (lnx - std::log(th[2]))));
}

struct Data {
    std::vector<std::array<double, kNq>> lnq;
    std::vector<double> lnA, y;
    std::vector<int> mat;
};

// One form fitted to the rows `idx`: its problem and solution, the exponents used (fitted or
// fixed) and the centring m of ln q (free form; zero for a fixed form).
struct FormFit {
    Problem pb;
    Solution s;
    std::array<double, kNq> e{}, m{};
    bool free = false;
    double lnX(const Data& d, std::size_t i) const {
        double l = d.lnA[i];
        for (std::size_t j = 0; j < kNq; ++j) l += e[j] * (d.lnq[i][j] - m[j]);
        return l;
    }
    double predict(const Data& d, std::size_t i) const { return logistic_ln(lnX(d, i), s.theta.data()); }
};

// e of the free form from its parameter vector: th[4..9] = e_E, e_K, e_Kfl, e_a, e_phi0, e_b and
// e_sigma_c = -1/2 - e_E - e_K - e_Kfl (the dimensional constraint).
std::array<double, kNq> free_exponents(const double* th) {
    std::array<double, kNq> e{};
    e[0] = th[4];
    e[1] = th[5];
    e[2] = th[6];
    e[kSigmaC] = -0.5 - th[4] - th[5] - th[6];
    e[4] = th[7];
    e[5] = th[8];
    e[6] = th[9];
    return e;
}

FormFit fit_fixed(const Data& d, const std::vector<std::size_t>& idx, const Seed& sd, const SolveOptions& so) {
    FormFit f;
    f.e = sd.e;
    std::vector<double> lnX, X, y;
    for (std::size_t i : idx) {
        lnX.push_back(f.lnX(d, i));
        X.push_back(std::exp(lnX.back()));
        y.push_back(d.y[i]);
    }
    f.pb.params = Logistic::specs(X, y);
    f.pb.y = y;
    f.pb.model = [lnX](const double* th, double* out) {
        for (std::size_t i = 0; i < lnX.size(); ++i) out[i] = logistic_ln(lnX[i], th);
    };
    f.s = solve(f.pb, so);
    return f;
}

FormFit fit_free(const Data& d, const std::vector<std::size_t>& idx, const std::vector<FormFit>& seeds,
                 const SolveOptions& so, std::vector<std::string>* warnings) {
    FormFit f;
    f.free = true;
    const std::size_t n = idx.size();
    std::array<double, kNq> spread{};
    for (std::size_t j = 0; j < kNq; ++j) {
        for (std::size_t i : idx) f.m[j] += d.lnq[i][j];
        f.m[j] /= static_cast<double>(n);
        for (std::size_t i : idx) spread[j] = std::max(spread[j], std::abs(d.lnq[i][j] - f.m[j]));
    }
    std::vector<double> lnA, A, y;
    std::vector<std::array<double, kNq>> dz;
    for (std::size_t i : idx) {
        lnA.push_back(d.lnA[i]);
        A.push_back(std::exp(d.lnA[i]));
        y.push_back(d.y[i]);
        std::array<double, kNq> z{};
        for (std::size_t j = 0; j < kNq; ++j) z[j] = d.lnq[i][j] - f.m[j];
        dz.push_back(z);
    }
    f.pb.params = Logistic::specs(A, y);
    double S = 0.0;
    for (std::size_t j = 0; j < kNq; ++j) S += (j == kSigmaC ? 3 * kEmax : kEmax) * spread[j];
    const auto [amin, amax] = std::minmax_element(lnA.begin(), lnA.end());
    f.pb.params[2].lo = std::exp(*amin - S - std::log(1e3));  // x0 of the centred X (Pa)
    f.pb.params[2].hi = std::exp(*amax + S + std::log(1e3));
    const std::array<std::size_t, 6> fitted = {0, 1, 2, 4, 5, 6};
    for (std::size_t j : fitted) {
        ParamSpec e{"e_" + std::string(kQ[j]), "1", Scale::Linear, Kind::Exponent, -kEmax, kEmax, 0.0, false};
        if (spread[j] < 1e-9) {
            e.fixed = true;
            if (warnings)
                warnings->push_back(fmt::format("power_law: {} does not vary over the runs; its exponent is fixed at 0",
                                                kQ[j]));
        }
        f.pb.params.push_back(e);
    }
    // starts: each fitted seed reading with x0 moved to the centred X (its sigma_c exponent follows
    // from the constraint, which both readings satisfy), and all exponents 0
    for (std::size_t r = 0; r < seeds.size(); ++r) {
        std::vector<double> th(seeds[r].s.theta.begin(), seeds[r].s.theta.begin() + 4);
        double shift = 0.0;
        for (std::size_t j = 0; j < kNq; ++j) shift += kSeeds[r].e[j] * f.m[j];
        th[2] = std::clamp(std::exp(std::log(th[2]) - shift), f.pb.params[2].lo, f.pb.params[2].hi);
        for (std::size_t k = 0; k < fitted.size(); ++k)
            th.push_back(f.pb.params[4 + k].fixed ? 0.0 : kSeeds[r].e[fitted[k]]);
        f.pb.extra_starts.push_back(th);
    }
    f.pb.y = y;
    f.pb.model = [lnA, dz](const double* th, double* out) {
        const auto e = free_exponents(th);
        for (std::size_t i = 0; i < lnA.size(); ++i) {
            double l = lnA[i];
            for (std::size_t j = 0; j < kNq; ++j) l += e[j] * dz[i][j];
            out[i] = logistic_ln(l, th);
        }
    };
    f.s = solve(f.pb, so);
    f.e = free_exponents(f.s.theta.data());
    return f;
}

// The covariance of two entries of the full parameter vector (0 when either is fixed).
double covariance(const Solution& s, std::size_t a, std::size_t b) {
    const auto ia = std::find(s.free_index.begin(), s.free_index.end(), a);
    const auto ib = std::find(s.free_index.begin(), s.free_index.end(), b);
    if (ia == s.free_index.end() || ib == s.free_index.end()) return 0.0;
    const auto pa = static_cast<std::size_t>(ia - s.free_index.begin());
    const auto pb = static_cast<std::size_t>(ib - s.free_index.begin());
    return s.correlation[pa][pb] * s.stderr_[a] * s.stderr_[b];
}

}  // namespace

CSolidFormResult rank_c_solid_forms(const Table& t, const CSolidFormOptions& o) {
    CSolidFormResult R;
    R.y_column = o.y_column;
    if (o.normalize != "eq11" && o.normalize != "plateaus")
        throw FitError(fmt::format("c_solid: unknown normalization '{}'; known: eq11, plateaus", o.normalize));
    R.normalization = o.normalize;
    if (o.folds < 2) throw FitError(fmt::format("c_solid: --folds {} must be at least 2", o.folds));
    std::vector<std::string> missing;
    const std::vector<const char*> a_cols = {col::strain_rate, col::viscosity, col::porosity, col::width,
                                             col::permeability};
    bool a_computed = true;
    for (const char* c : a_cols) a_computed = a_computed && t.has(c);
    if (!a_computed && !t.has(col::a_fluid)) missing.emplace_back(col::a_fluid);
    for (const char* c : {col::young, col::bulk, col::porosity, col::b_factor, col::sigma_c, kFluidBulk})
        if (!t.has(c)) missing.emplace_back(c);
    if (!t.has(col::biot) && !t.has(col::grain_bulk))
        missing.push_back(std::string(col::grain_bulk) + " (or " + col::biot + ")");
    if (!t.has(o.y_column)) missing.push_back(o.y_column);
    if (o.normalize == "eq11" && !t.has(col::sigma_min_eq11)) missing.emplace_back(col::sigma_min_eq11);
    if (!missing.empty())
        throw FitError(fmt::format("{}: c_solid needs column(s) {}; columns present: {}",
                                   t.source.empty() ? "table" : t.source, fmt::join(missing, ", "), t.column_list()));

    const auto E = t.column(col::young), K = t.column(col::bulk), phi = t.column(col::porosity),
               b = t.column(col::b_factor), sc = t.column(col::sigma_c), Kfl = t.column(kFluidBulk),
               sig = t.column(o.y_column.c_str());
    std::vector<double> a;
    if (t.has(col::biot)) a = t.column(col::biot);
    else {
        const auto Ks = t.column(col::grain_bulk);
        for (std::size_t i = 0; i < K.size(); ++i) a.push_back(1.0 - K[i] / Ks[i]);  // a = 1 - K / Ks
    }
    std::vector<double> A;
    if (a_computed) {
        const auto ed = t.column(col::strain_rate), eta = t.column(col::viscosity), W = t.column(col::width),
                   k = t.column(col::permeability);
        for (std::size_t i = 0; i < ed.size(); ++i) A.push_back(ed[i] * eta[i] * phi[i] * W[i] * W[i] / (4.0 * k[i]));
    } else A = t.column(col::a_fluid);
    std::vector<double> smin;
    if (o.normalize == "eq11") smin = t.column(col::sigma_min_eq11);

    // ---- rows and materials ----
    Data d;
    std::map<std::array<double, kNq>, int> material_of;
    std::vector<double> raw;  // strength of each used row
    std::size_t dropped = 0, invalid = 0;
    for (std::size_t i = 0; i < t.rows.size(); ++i) {
        if (t.left_out_as_invalid(i, {o.y_column})) {
            ++invalid;
            continue;
        }
        const std::array<double, kNq> q = {E[i], law::CSolid::seed_bulk_modulus(K[i]), Kfl[i], sc[i], a[i], phi[i], b[i]};
        std::string bad;
        for (std::size_t j = 0; j < kNq && bad.empty(); ++j)
            if (!(std::isfinite(q[j]) && q[j] > 0.0)) bad = fmt::format("{} = {} must be a positive finite number", kQ[j], q[j]);
        if (bad.empty() && !(std::isfinite(A[i]) && A[i] > 0.0))
            bad = fmt::format("A_fluid = {} must be a positive finite number (check eps_dot, eta, phi0, W, k)", A[i]);
        double y = sig[i];
        if (bad.empty() && o.normalize == "eq11") y = (sig[i] - smin[i]) / (sc[i] - smin[i]);
        if (bad.empty() && !std::isfinite(y)) bad = fmt::format("{} (normalized) is not a finite number", o.y_column);
        if (!bad.empty()) {
            if (!o.drop_nonfinite) throw FitError(fmt::format("{}: {}", t.where(i), bad));
            ++dropped;
            continue;
        }
        std::array<double, kNq> l{};
        for (std::size_t j = 0; j < kNq; ++j) l[j] = std::log(q[j]);
        d.lnq.push_back(l);
        d.lnA.push_back(std::log(A[i]));
        d.y.push_back(y);
        raw.push_back(sig[i]);
        const auto [it, fresh] = material_of.emplace(q, static_cast<int>(material_of.size()));
        d.mat.push_back(it->second);
        R.rows.push_back(i);
        R.a_fluid.push_back(A[i]);
    }
    if (dropped) R.warnings.push_back(fmt::format("{} rows dropped (missing or non-positive inputs)", dropped));
    if (invalid) R.warnings.push_back(outside_validity_warning(invalid, {o.y_column}));
    const std::size_t n = d.y.size();
    R.n_points = n;
    R.n_materials = material_of.size();
    if (R.n_materials < 3)
        throw FitError(fmt::format("c_solid: {} material(s) in the table; ranking forms needs at least 3 (a study that "
                                   "varies the material, e.g. studies/fig2-quick.toml)",
                                   R.n_materials));
    if (o.normalize == "plateaus") {
        // each material by its own plateaus: the strengths at its smallest and its largest A
        for (std::size_t m = 0; m < R.n_materials; ++m) {
            std::size_t lo = n, hi = n;
            for (std::size_t i = 0; i < n; ++i) {
                if (d.mat[i] != static_cast<int>(m)) continue;
                if (lo == n || d.lnA[i] < d.lnA[lo]) lo = i;
                if (hi == n || d.lnA[i] > d.lnA[hi]) hi = i;
            }
            if (lo == hi || raw[lo] == raw[hi])
                throw FitError(fmt::format("c_solid: material {} (table {}) has one value of A or equal plateaus; "
                                           "normalize = plateaus needs its drained and undrained ends",
                                           m, t.where(R.rows[lo])));
            for (std::size_t i = 0; i < n; ++i)
                if (d.mat[i] == static_cast<int>(m)) d.y[i] = (raw[i] - raw[hi]) / (raw[lo] - raw[hi]);
        }
    }
    R.y = d.y;
    R.material = d.mat;
    if (n < 15)
        throw FitError(fmt::format("c_solid: too few points: {} usable runs (need at least 15){}", n,
                                   invalid ? fmt::format("; {} more were left out as beyond the model's measured validity "
                                                         "(--include-outside-validity keeps them)", invalid)
                                           : std::string()));

    SolveOptions so;
    so.n_random_starts = o.n_random_starts;
    so.seed = o.seed;

    // ---- folds: whole materials held out, assigned by a seeded permutation ----
    const int F = std::min<int>(o.folds, static_cast<int>(R.n_materials));
    R.folds = F;
    std::vector<int> perm(R.n_materials), fold_of(R.n_materials);
    std::iota(perm.begin(), perm.end(), 0);
    std::mt19937_64 rng(o.seed);
    for (std::size_t i = perm.size() - 1; i > 0; --i) {
        const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;  // uniform [0, 1), platform independent
        std::swap(perm[i], perm[static_cast<std::size_t>(u * static_cast<double>(i + 1))]);
    }
    for (std::size_t k = 0; k < perm.size(); ++k) fold_of[static_cast<std::size_t>(perm[k])] = static_cast<int>(k) % F;

    // ---- in sample, then held out ----
    std::vector<std::size_t> all(n);
    std::iota(all.begin(), all.end(), 0);
    std::vector<FormFit> full;
    for (const Seed& sd : kSeeds) full.push_back(fit_fixed(d, all, sd, so));
    full.push_back(fit_free(d, all, full, so, &R.warnings));
    std::vector<double> sse(full.size(), 0.0);
    for (int f = 0; f < F; ++f) {
        std::vector<std::size_t> train, test;
        for (std::size_t i = 0; i < n; ++i) (fold_of[static_cast<std::size_t>(d.mat[i])] == f ? test : train).push_back(i);
        std::vector<FormFit> ff;
        for (const Seed& sd : kSeeds) ff.push_back(fit_fixed(d, train, sd, so));
        ff.push_back(fit_free(d, train, ff, so, nullptr));
        for (std::size_t k = 0; k < ff.size(); ++k)
            for (std::size_t i : test) sse[k] += std::pow(d.y[i] - ff[k].predict(d, i), 2);
    }

    for (std::size_t k = 0; k < full.size(); ++k) {
        const FormFit& ft = full[k];
        CSolidForm c;
        c.fitted_exponents = ft.free;
        c.name = ft.free ? "power_law" : kSeeds[k].name;
        c.formula = ft.free ? "prod q^e over E, K, K_fl, sigma_c, a, phi0, b; e_sigma_c = -1/2 - e_E - e_K - e_K_fl"
                            : kSeeds[k].formula;
        std::vector<double> X(n);
        for (std::size_t i = 0; i < n; ++i) X[i] = std::exp(ft.lnX(d, i));
        c.fit = make_result("c_solid:" + c.name, ft.pb, ft.s, o.seed);
        if (ft.free) {
            // X = A prod q^e (dimensionless): move x0 from the centred X, ln x0 = ln x0_c + sum e_j m_j,
            // its error by the delta method over ln x0_c and the fitted exponents.
            double shift = 0.0;
            for (std::size_t j = 0; j < kNq; ++j) shift += ft.e[j] * ft.m[j];
            for (std::size_t i = 0; i < n; ++i) X[i] *= std::exp(shift);
            // gradient of ln x0 in the full vector: d/d ln x0_c = 1 (x0_c: stderr in Pa -> relative),
            // d/d e_j = m_j - m_sigma_c for the stress ones (through e_sigma_c), m_j for the others
            std::vector<double> g(ft.s.theta.size(), 0.0);
            const std::array<std::size_t, 6> fitted = {0, 1, 2, 4, 5, 6};
            for (std::size_t k2 = 0; k2 < fitted.size(); ++k2) {
                const std::size_t j = fitted[k2];
                g[4 + k2] = j < kNstress ? ft.m[j] - ft.m[kSigmaC] : ft.m[j];
            }
            const double x0c = ft.s.theta[2];
            double var = 0.0;
            std::vector<double> gg = g;
            gg[2] = 1.0 / x0c;  // ln x0_c = ln(theta_2)
            for (std::size_t p = 0; p < gg.size(); ++p)
                for (std::size_t q = 0; q < gg.size(); ++q)
                    if (gg[p] != 0.0 && gg[q] != 0.0) var += gg[p] * gg[q] * covariance(ft.s, p, q);
            for (auto& p : c.fit.params)
                if (p.name == "x0") {
                    p.value = x0c * std::exp(shift);
                    p.std_error = p.value * std::sqrt(std::max(var, 0.0));
                    p.lo *= std::exp(shift);
                    p.hi *= std::exp(shift);
                }
            for (std::size_t k2 = 0; k2 < fitted.size(); ++k2) {
                const std::size_t j = fitted[k2];
                c.exponent_stderr[kQ[j]] = ft.s.stderr_[4 + k2];
            }
            double v = 0.0;  // e_sigma_c = -1/2 - (e_E + e_K + e_Kfl)
            for (std::size_t p = 4; p < 7; ++p)
                for (std::size_t q = 4; q < 7; ++q) v += covariance(ft.s, p, q);
            c.exponent_stderr[kQ[kSigmaC]] = std::sqrt(std::max(v, 0.0));
        }
        for (auto& p : c.fit.params)
            if (p.name == "x0") p.unit = "1";
        c.fit.x = X;
        c.fit.rows = R.rows;
        c.fit.x_column = "A_fluid*C_solid/B0";
        c.fit.x_label = "A_fluid C_solid / B0 [-]";
        c.fit.y_column = o.normalize == "eq11" ? "(" + o.y_column + " - sigma_min_eq11)/(sigma_c - sigma_min_eq11)"
                                               : "(" + o.y_column + " - undrained plateau)/(drained - undrained plateau)";
        c.fit.y_label = o.normalize == "eq11" ? "(sigma - sigma_min)/(sigma_c - sigma_min) [-]"
                                              : "(sigma - sigma_undrained)/(sigma_drained - sigma_undrained) [-]";
        for (std::size_t j = 0; j < kNq; ++j) c.exponents[kQ[j]] = ft.e[j];
        c.rms = std::sqrt(ft.s.chi2 / static_cast<double>(n - ft.s.n_free));
        c.cv_rms = std::sqrt(sse[k] / static_cast<double>(n));
        c.bic = ft.s.bic;
        R.forms.push_back(std::move(c));
    }
    // ---- ranks ----
    std::vector<std::size_t> order(R.forms.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](auto x, auto y) { return R.forms[x].bic < R.forms[y].bic; });
    for (std::size_t r = 0; r < order.size(); ++r) {
        R.forms[order[r]].rank_bic = static_cast<int>(r) + 1;
        R.forms[order[r]].delta_bic = R.forms[order[r]].bic - R.forms[order[0]].bic;
    }
    std::stable_sort(R.forms.begin(), R.forms.end(), [](const auto& x, const auto& y) { return x.cv_rms < y.cv_rms; });
    for (std::size_t r = 0; r < R.forms.size(); ++r) R.forms[r].rank_cv = static_cast<int>(r) + 1;
    return R;
}

nlohmann::json to_json(const CSolidFormResult& r) {
    nlohmann::json forms = nlohmann::json::array();
    auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
    for (const auto& c : r.forms) {
        nlohmann::json e = nlohmann::json::object(), es = nlohmann::json::object();
        for (const auto& [k, v] : c.exponents) e[k] = num(v);
        for (const auto& [k, v] : c.exponent_stderr) es[k] = num(v);
        nlohmann::json j = {{"name", c.name},        {"formula", c.formula}, {"fitted_exponents", c.fitted_exponents},
                            {"exponents", e},        {"rms", num(c.rms)},    {"cv_rms", num(c.cv_rms)},
                            {"bic", num(c.bic)},     {"delta_bic", num(c.delta_bic)},
                            {"rank_cv", c.rank_cv},  {"rank_bic", c.rank_bic}, {"fit", to_json(c.fit)}};
        if (c.fitted_exponents) j["exponent_stderr"] = es;
        forms.push_back(j);
    }
    return {{"law", "c_solid"},
            {"normalization", r.normalization},
            {"y_column", r.y_column},
            {"n_points", r.n_points},
            {"n_materials", r.n_materials},
            {"folds", r.folds},
            {"measure", "cv_rms: sqrt(mean squared residual) on held-out materials (k-fold), y units; rank also by BIC"},
            {"best", r.forms.empty() ? "" : r.forms.front().name},
            {"candidates", forms},
            {"warnings", r.warnings}};
}

std::string format_table(const CSolidFormResult& r) {
    std::string s = fmt::format("C_solid forms: {} runs, {} materials, normalization {}, {}-fold cross-validation over "
                                "materials\n",
                                r.n_points, r.n_materials, r.normalization, r.folds);
    s += fmt::format("{:<16} {:>10} {:>10} {:>10} {:>8}  {}\n", "form", "cv_rms", "rms", "delta_BIC", "p", "formula");
    for (const auto& c : r.forms) {
        double p = 0.0;
        for (const auto& q : c.fit.params)
            if (q.name == "p") p = q.value;
        s += fmt::format("{:<16} {:>10.4g} {:>10.4g} {:>10.3g} {:>8.3g}  {}\n", c.name, c.cv_rms, c.rms, c.delta_bic, p,
                         c.formula);
        if (c.fitted_exponents) {
            std::string line = "    exponents:";
            for (const char* q : kQ)
                line += fmt::format(" {} {:+.3f} ± {:.3f};", q, c.exponents.at(q), c.exponent_stderr.at(q));
            s += line + "\n";
        }
    }
    for (const auto& w : r.warnings) s += "warning: " + w + "\n";
    return s;
}

}  // namespace hca::fit
