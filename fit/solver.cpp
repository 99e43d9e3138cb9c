#include "fit/solver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>

#include <fmt/format.h>
#include <gsl/gsl_blas.h>
#include <gsl/gsl_cdf.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <nlopt.hpp>

#include "fit/error.hpp"

namespace hca::fit {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kLn10 = 2.302585092994045684;
constexpr double kBadResidual = 1e100;  // stands in for a non-finite model value

// Internal coordinates of the free parameters: u = log10(theta) or theta / scale.
struct Coords {
    std::vector<std::size_t> idx;
    std::vector<double> ulo, uhi, scale;
    std::vector<bool> log;

    explicit Coords(const std::vector<ParamSpec>& ps) {
        for (std::size_t j = 0; j < ps.size(); ++j) {
            if (ps[j].fixed) continue;
            idx.push_back(j);
            const bool lg = ps[j].scale == Scale::Log;
            log.push_back(lg);
            const double s = lg ? 1.0 : std::max({std::abs(ps[j].lo), std::abs(ps[j].hi), 1e-300});
            scale.push_back(s);
            ulo.push_back(lg ? std::log10(ps[j].lo) : ps[j].lo / s);
            uhi.push_back(lg ? std::log10(ps[j].hi) : ps[j].hi / s);
        }
    }
    [[nodiscard]] std::size_t size() const { return idx.size(); }
    [[nodiscard]] double to_u(std::size_t k, double th) const { return log[k] ? std::log10(th) : th / scale[k]; }
    [[nodiscard]] double to_theta(std::size_t k, double u) const { return log[k] ? std::pow(10.0, u) : u * scale[k]; }
    // Polish coordinates: u = lo + (hi - lo) (1 + sin t) / 2 keeps u inside the bounds (MINUIT/lmfit).
    [[nodiscard]] double t_to_u(std::size_t k, double t) const {
        return ulo[k] + (uhi[k] - ulo[k]) * 0.5 * (1.0 + std::sin(t));
    }
    [[nodiscard]] double u_to_t(std::size_t k, double u) const {
        const double w = uhi[k] - ulo[k];
        const double uc = std::clamp(u, ulo[k] + 1e-3 * w, uhi[k] - 1e-3 * w);
        return std::asin(std::clamp(2.0 * (uc - ulo[k]) / w - 1.0, -1.0, 1.0));
    }
};

struct Context {
    const Problem* pb = nullptr;
    const Coords* c = nullptr;
    std::vector<double> theta, yhat, sw;  // sw = sqrt(weight) / sigma per point
    std::vector<double> rbuf;             // scratch residuals
    long evals = 0;

    // Weighted residuals (yhat - y) * sw for internal vector u.
    void residuals_u(const double* u, double* r) {
        for (std::size_t k = 0; k < c->size(); ++k) theta[c->idx[k]] = c->to_theta(k, u[k]);
        pb->model(theta.data(), yhat.data());
        ++evals;
        for (std::size_t i = 0; i < yhat.size(); ++i) {
            const double v = (yhat[i] - pb->y[i]) * sw[i];
            r[i] = std::isfinite(v) ? v : kBadResidual;
        }
    }
    double chi2_u(const double* u) {
        rbuf.resize(yhat.size());
        residuals_u(u, rbuf.data());
        double s = 0.0;
        for (double v : rbuf) s += v * v;
        return std::isfinite(s) ? s : kInf;
    }
};

int gsl_f(const gsl_vector* t, void* data, gsl_vector* f) {
    auto* ctx = static_cast<Context*>(data);
    std::vector<double> u(ctx->c->size());
    for (std::size_t k = 0; k < u.size(); ++k) u[k] = ctx->c->t_to_u(k, gsl_vector_get(t, k));
    if (f->stride == 1) {
        ctx->residuals_u(u.data(), f->data);
    } else {  // GSL's finite-difference Jacobian passes strided column views
        std::vector<double> r(f->size);
        ctx->residuals_u(u.data(), r.data());
        for (std::size_t i = 0; i < r.size(); ++i) gsl_vector_set(f, i, r[i]);
    }
    return GSL_SUCCESS;
}

struct Polish {
    std::vector<double> u;
    double chi2 = kInf;
    int status = 0;
};

// One Levenberg-Marquardt polish (GSL trust region, More scaling, central differences).
Polish polish(Context& ctx, const std::vector<double>& u0) {
    const std::size_t n = ctx.pb->y.size(), p = ctx.c->size();
    gsl_multifit_nlinear_fdf fdf{};
    fdf.f = gsl_f;
    fdf.df = nullptr;
    fdf.fvv = nullptr;
    fdf.n = n;
    fdf.p = p;
    fdf.params = &ctx;
    gsl_multifit_nlinear_parameters par = gsl_multifit_nlinear_default_parameters();
    par.trs = gsl_multifit_nlinear_trs_lm;
    par.scale = gsl_multifit_nlinear_scale_more;
    par.fdtype = GSL_MULTIFIT_NLINEAR_CTRDIFF;
    std::unique_ptr<gsl_multifit_nlinear_workspace, decltype(&gsl_multifit_nlinear_free)> w(
        gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &par, n, p), &gsl_multifit_nlinear_free);
    std::unique_ptr<gsl_vector, decltype(&gsl_vector_free)> t(gsl_vector_alloc(p), &gsl_vector_free);
    for (std::size_t k = 0; k < p; ++k) gsl_vector_set(t.get(), k, ctx.c->u_to_t(k, u0[k]));
    Polish out;
    int info = 0;
    out.status = gsl_multifit_nlinear_init(t.get(), &fdf, w.get());
    if (out.status == GSL_SUCCESS)
        out.status = gsl_multifit_nlinear_driver(300, 1e-12, 1e-12, 0.0, nullptr, nullptr, &info, w.get());
    const gsl_vector* x = gsl_multifit_nlinear_position(w.get());
    out.u.resize(p);
    for (std::size_t k = 0; k < p; ++k) out.u[k] = ctx.c->t_to_u(k, gsl_vector_get(x, k));
    out.chi2 = ctx.chi2_u(out.u.data());
    return out;
}

double nlopt_obj(unsigned n, const double* u, double* grad, void* data) {
    (void)n;
    (void)grad;  // derivative-free
    return static_cast<Context*>(data)->chi2_u(u);
}

double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

double percentile(std::vector<double> v, double q) {
    std::sort(v.begin(), v.end());
    const double pos = q * static_cast<double>(v.size() - 1);
    const auto i = static_cast<std::size_t>(std::floor(pos));
    const double f = pos - static_cast<double>(i);
    return i + 1 < v.size() ? v[i] * (1.0 - f) + v[i + 1] * f : v[i];
}

}  // namespace

Solution solve(const Problem& pb, const SolveOptions& opt) {
    gsl_set_error_handler_off();  // report GSL failures as status codes, never abort()
    const std::size_t n = pb.y.size();
    const Coords c(pb.params);
    const std::size_t p = c.size();
    for (const auto& ps : pb.params) {
        if (!(ps.lo <= ps.hi) || !std::isfinite(ps.lo) || !std::isfinite(ps.hi))
            throw FitError(fmt::format("parameter '{}': invalid bounds [{}, {}]", ps.name, ps.lo, ps.hi));
        if (ps.scale == Scale::Log && !(ps.lo > 0.0))
            throw FitError(fmt::format("parameter '{}' is fitted in log space and needs positive bounds, got [{}, {}]",
                                       ps.name, ps.lo, ps.hi));
        if (!ps.fixed && ps.lo == ps.hi)
            throw FitError(fmt::format("parameter '{}': empty bound interval [{}, {}]; use fix instead", ps.name, ps.lo, ps.hi));
    }
    if (p == 0) throw FitError("no free parameters: every parameter is fixed");
    if (n <= p)
        throw FitError(fmt::format("too few points: {} points for {} free parameters (need at least {})", n, p, p + 1));
    if (!pb.sigma.empty() && pb.sigma.size() != n) throw FitError("sigma has a different length than y");

    Context ctx;
    ctx.pb = &pb;
    ctx.c = &c;
    ctx.theta.resize(pb.params.size());
    for (std::size_t j = 0; j < pb.params.size(); ++j) ctx.theta[j] = pb.params[j].value;
    ctx.yhat.resize(n);
    ctx.sw.assign(n, 1.0);
    for (std::size_t i = 0; i < n; ++i) {
        if (!std::isfinite(pb.y[i])) throw FitError(fmt::format("y value {} is not finite", i + 1));
        if (!pb.sigma.empty()) {
            if (!(pb.sigma[i] > 0.0) || !std::isfinite(pb.sigma[i]))
                throw FitError(fmt::format("sigma value {} is not a positive finite number", i + 1));
            ctx.sw[i] = 1.0 / pb.sigma[i];
        }
    }

    Solution s;
    s.n_points = n;
    s.n_free = p;
    s.free_index = c.idx;
    s.weighted = !pb.sigma.empty();
    s.covariance_scaled = !s.weighted;

    // ---- global stage: DIRECT-L over the internal box ----
    std::vector<std::vector<double>> starts_u;
    std::vector<std::string> origins;
    {
        nlopt::opt g(nlopt::GN_DIRECT_L, static_cast<unsigned>(p));
        g.set_lower_bounds(c.ulo);
        g.set_upper_bounds(c.uhi);
        g.set_min_objective(nlopt_obj, &ctx);
        const int maxeval = opt.global_maxeval > 0 ? opt.global_maxeval
                                                   : static_cast<int>(std::min<std::size_t>(6000, 400 + 150 * p * p));
        g.set_maxeval(maxeval);
        std::vector<double> u(p);
        for (std::size_t k = 0; k < p; ++k) u[k] = 0.5 * (c.ulo[k] + c.uhi[k]);
        double f = kInf;
        const long e0 = ctx.evals;
        try {
            g.optimize(u, f);
        } catch (const std::exception&) {
            // roundoff / forced stop: DIRECT still leaves its best point in u
            f = ctx.chi2_u(u.data());
        }
        s.global_evaluations = static_cast<int>(ctx.evals - e0);
        s.global_chi2 = f;
        starts_u.push_back(u);
        origins.emplace_back("global");
    }
    auto natural_to_u = [&](const std::vector<double>& th) {
        std::vector<double> u(p);
        for (std::size_t k = 0; k < p; ++k) {
            const double v = th[c.idx[k]];
            u[k] = (c.log[k] && !(v > 0.0)) ? 0.5 * (c.ulo[k] + c.uhi[k]) : c.to_u(k, v);
            if (!std::isfinite(u[k])) u[k] = 0.5 * (c.ulo[k] + c.uhi[k]);
        }
        return u;
    };
    {
        std::vector<double> th(pb.params.size());
        for (std::size_t j = 0; j < th.size(); ++j) th[j] = pb.params[j].value;
        starts_u.push_back(natural_to_u(th));
        origins.emplace_back("guess");
    }
    for (const auto& e : pb.extra_starts) {
        if (e.size() != pb.params.size()) throw FitError("extra start has the wrong length");
        starts_u.push_back(natural_to_u(e));
        origins.emplace_back("extra");
    }
    std::mt19937_64 rng(opt.seed);
    for (int r = 0; r < opt.n_random_starts; ++r) {
        std::vector<double> u(p);
        for (std::size_t k = 0; k < p; ++k) u[k] = c.ulo[k] + (c.uhi[k] - c.ulo[k]) * uniform01(rng);
        starts_u.push_back(u);
        origins.emplace_back("random");
    }

    // ---- local polish from every start ----
    std::vector<Polish> pol;
    std::size_t best = 0;
    for (std::size_t k = 0; k < starts_u.size(); ++k) {
        pol.push_back(polish(ctx, starts_u[k]));
        if (pol[k].chi2 < pol[best].chi2) best = k;
    }
    const std::vector<double> ub = pol[best].u;

    auto full_theta = [&](const std::vector<double>& u) {
        std::vector<double> th = ctx.theta;
        for (std::size_t k = 0; k < p; ++k) th[c.idx[k]] = c.to_theta(k, u[k]);
        return th;
    };
    s.theta = full_theta(ub);

    // ---- quality ----
    std::vector<double> r(n);
    ctx.residuals_u(ub.data(), r.data());
    s.yhat = ctx.yhat;
    s.residuals.resize(n);
    double wsum = 0.0, wy = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        s.residuals[i] = pb.y[i] - s.yhat[i];
        wsum += ctx.sw[i] * ctx.sw[i];
        wy += ctx.sw[i] * ctx.sw[i] * pb.y[i];
    }
    const double ybar = wy / wsum;
    double sst = 0.0;
    for (std::size_t i = 0; i < n; ++i) sst += std::pow((pb.y[i] - ybar) * ctx.sw[i], 2);
    s.chi2 = pol[best].chi2;
    const double dof = static_cast<double>(n - p);
    const double dn = static_cast<double>(n);
    s.reduced_chi2 = s.chi2 / dof;
    s.r2 = sst > 0.0 ? 1.0 - s.chi2 / sst : kNaN;
    // lmfit's definitions: aic = n ln(chi2/n) + 2 k, bic = n ln(chi2/n) + ln(n) k
    const double lnchi = std::log(std::max(s.chi2, std::numeric_limits<double>::min()) / dn);
    s.aic = dn * lnchi + 2.0 * static_cast<double>(p);
    s.bic = dn * lnchi + std::log(dn) * static_cast<double>(p);

    // ---- covariance from the Jacobian in internal coordinates (central differences) ----
    std::vector<double> su(p, kInf);
    s.correlation.assign(p, std::vector<double>(p, kNaN));
    {
        std::unique_ptr<gsl_matrix, decltype(&gsl_matrix_free)> J(gsl_matrix_alloc(n, p), &gsl_matrix_free);
        std::unique_ptr<gsl_matrix, decltype(&gsl_matrix_free)> C(gsl_matrix_alloc(p, p), &gsl_matrix_free);
        std::vector<double> rp(n), rm(n), u = ub;
        std::vector<double> colnorm(p, 0.0);
        for (std::size_t k = 0; k < p; ++k) {
            const double h = 1e-6 * std::max(1.0, std::abs(ub[k]));
            u[k] = ub[k] + h;
            ctx.residuals_u(u.data(), rp.data());
            u[k] = ub[k] - h;
            ctx.residuals_u(u.data(), rm.data());
            u[k] = ub[k];
            for (std::size_t i = 0; i < n; ++i) {
                const double d = (rp[i] - rm[i]) / (2.0 * h);
                gsl_matrix_set(J.get(), i, k, d);
                colnorm[k] += d * d;
            }
        }
        gsl_multifit_nlinear_covar(J.get(), 0.0, C.get());
        const double scale = s.covariance_scaled ? s.reduced_chi2 : 1.0;
        for (std::size_t k = 0; k < p; ++k) {
            const double v = gsl_matrix_get(C.get(), k, k) * scale;
            su[k] = (colnorm[k] > 0.0 && v > 0.0 && std::isfinite(v)) ? std::sqrt(v) : kInf;
        }
        for (std::size_t a = 0; a < p; ++a)
            for (std::size_t b = 0; b < p; ++b) {
                const double ca = gsl_matrix_get(C.get(), a, a), cb = gsl_matrix_get(C.get(), b, b);
                const double rr = gsl_matrix_get(C.get(), a, b) / std::sqrt(ca * cb);
                s.correlation[a][b] = (std::isfinite(su[a]) && std::isfinite(su[b]) && std::isfinite(rr)) ? rr : kNaN;
            }
    }
    s.stderr_.assign(pb.params.size(), kNaN);
    s.at_bound.assign(pb.params.size(), false);
    for (std::size_t k = 0; k < p; ++k) {
        const std::size_t j = c.idx[k];
        // delta method for log10 parameters: d theta = theta ln(10) d u
        s.stderr_[j] = c.log[k] ? s.theta[j] * kLn10 * su[k] : c.scale[k] * su[k];
        const double w = c.uhi[k] - c.ulo[k];
        s.at_bound[j] = (ub[k] - c.ulo[k]) < 1e-4 * w || (c.uhi[k] - ub[k]) < 1e-4 * w;
    }

    // ---- starts and their spread ----
    const double chi_unit = s.covariance_scaled ? s.reduced_chi2 : 1.0;
    for (std::size_t k = 0; k < pol.size(); ++k) {
        s.starts.push_back({origins[k], full_theta(pol[k].u), pol[k].chi2, pol[k].status});
        const bool same = (pol[k].chi2 - s.chi2) <= 0.01 * chi_unit;
        if (!same) continue;
        ++s.n_at_best;
        for (std::size_t q = 0; q < p; ++q)
            if (std::isfinite(su[q]) && std::abs(pol[k].u[q] - ub[q]) > 3.0 * su[q]) {
                s.warnings.push_back(fmt::format(
                    "parameter '{}': start '{}' reaches the same chi2 with a value {} sigma away (flat direction or "
                    "several minima)", pb.params[c.idx[q]].name, origins[k], std::abs(pol[k].u[q] - ub[q]) / su[q]));
                s.constrained = false;
            }
    }

    // ---- constrained? ----
    double yrange = 0.0;
    {
        const auto [mn, mx] = std::minmax_element(pb.y.begin(), pb.y.end());
        yrange = *mx - *mn;
    }
    if (!(sst > 0.0)) {
        s.warnings.emplace_back("all y values are identical: nothing to fit");
        s.constrained = false;
    } else if (p >= 2) {
        const double df1 = static_cast<double>(p - 1);
        const double F = ((sst - s.chi2) / df1) / (s.chi2 / dof);
        s.f_test_p = s.chi2 > 0.0 ? (F > 0.0 ? gsl_cdf_fdist_Q(F, df1, dof) : 1.0) : 0.0;
        if (s.f_test_p > opt.unconstrained_p_value) {
            s.warnings.push_back(fmt::format("the variation of y is indistinguishable from noise (F-test against a "
                                             "constant: p = {:.3g} > {}); the law is not constrained by these data",
                                             s.f_test_p, opt.unconstrained_p_value));
            s.constrained = false;
        }
    }
    for (std::size_t k = 0; k < p; ++k) {
        const std::size_t j = c.idx[k];
        const ParamSpec& ps = pb.params[j];
        const double se = s.stderr_[j];
        bool bad = !std::isfinite(se);
        std::string why = "its standard error is not finite (no information in the data)";
        if (!bad && c.log[k] && su[k] > 1.0) {
            bad = true;
            why = fmt::format("its standard error spans {:.3g} decades", su[k]);
        } else if (!bad && !c.log[k] && ps.kind == Kind::Level && se > yrange) {
            bad = true;
            why = fmt::format("its standard error {:.3g} exceeds the y range {:.3g}", se, yrange);
        } else if (!bad && !c.log[k] && ps.kind != Kind::Level && se > std::max(std::abs(s.theta[j]), 1.0)) {
            bad = true;
            why = fmt::format("its standard error {:.3g} exceeds max(|value|, 1)", se);
        }
        if (bad) {
            s.warnings.push_back(fmt::format("parameter '{}' is not constrained: {}", ps.name, why));
            s.constrained = false;
        }
        if (s.at_bound[j]) {
            s.warnings.push_back(fmt::format("parameter '{}' = {:.6g} is at its bound [{:.6g}, {:.6g}]: the value is "
                                             "set by the bound, not by the data", ps.name, s.theta[j], ps.lo, ps.hi));
            s.constrained = false;
        }
    }
    for (std::size_t a = 0; a < p; ++a)
        for (std::size_t b = a + 1; b < p; ++b)
            if (std::abs(s.correlation[a][b]) > 0.9999) {
                s.warnings.push_back(fmt::format("parameters '{}' and '{}' are almost perfectly correlated (r = {:.6f}): "
                                                 "only a combination of them is determined",
                                                 pb.params[c.idx[a]].name, pb.params[c.idx[b]].name, s.correlation[a][b]));
                s.constrained = false;
            }
    if (pol[best].status != GSL_SUCCESS)
        s.warnings.push_back(fmt::format("local polish ended with GSL status '{}'", gsl_strerror(pol[best].status)));

    // ---- bootstrap: case resampling = integer multiplicity weights; one polish from the best fit ----
    if (opt.bootstrap > 0) {
        std::mt19937_64 brng(opt.bootstrap_seed);
        std::vector<std::vector<double>> samples(p);
        const std::vector<double> sw0 = ctx.sw;
        for (int b = 0; b < opt.bootstrap; ++b) {
            std::vector<double> mult(n, 0.0);
            for (std::size_t i = 0; i < n; ++i) {
                auto pick = static_cast<std::size_t>(uniform01(brng) * dn);
                mult[std::min(pick, n - 1)] += 1.0;
            }
            for (std::size_t i = 0; i < n; ++i) ctx.sw[i] = sw0[i] * std::sqrt(mult[i]);
            const Polish q = polish(ctx, ub);
            if (!std::isfinite(q.chi2)) { ++s.bootstrap_failed; continue; }
            std::vector<double> theta = s.theta;
            for (std::size_t k = 0; k < p; ++k) {
                samples[k].push_back(c.to_theta(k, q.u[k]));
                theta[c.idx[k]] = samples[k].back();
            }
            s.bootstrap_theta.push_back(std::move(theta));
        }
        ctx.sw = sw0;
        s.bootstrap_n = opt.bootstrap - s.bootstrap_failed;
        s.bootstrap.assign(pb.params.size(), BootstrapParam{kNaN, kNaN, kNaN});
        if (s.bootstrap_n >= 2)
            for (std::size_t k = 0; k < p; ++k) {
                const auto& v = samples[k];
                double m = 0.0, m2 = 0.0;
                for (double x : v) m += x;
                m /= static_cast<double>(v.size());
                for (double x : v) m2 += (x - m) * (x - m);
                s.bootstrap[c.idx[k]] = {percentile(v, 0.025), percentile(v, 0.975),
                                         std::sqrt(m2 / static_cast<double>(v.size() - 1))};
            }
    }
    return s;
}

}  // namespace hca::fit
