#include "fit/fit_law.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "fit/error.hpp"
#include "fit/laws.hpp"

namespace hca::fit {

const ParamResult& FitResult::param(const std::string& name) const {
    for (const auto& p : params)
        if (p.name == name) return p;
    throw FitError(fmt::format("result of '{}' has no parameter '{}'", law, name));
}

FitResult make_result(const std::string& law, const Problem& pb, const Solution& s, std::uint64_t seed) {
    FitResult r;
    r.law = law;
    for (std::size_t j = 0; j < pb.params.size(); ++j) {
        const ParamSpec& ps = pb.params[j];
        ParamResult pr;
        pr.name = ps.name;
        pr.unit = ps.unit;
        pr.value = s.theta[j];
        pr.std_error = s.stderr_[j];
        pr.fixed = ps.fixed;
        pr.at_bound = s.at_bound[j];
        pr.log_space = ps.scale == Scale::Log;
        pr.lo = ps.lo;
        pr.hi = ps.hi;
        if (!s.bootstrap.empty() && !ps.fixed) pr.bootstrap = s.bootstrap[j];
        r.params.push_back(pr);
    }
    r.quality = {s.r2, s.chi2, s.reduced_chi2, s.aic, s.bic, s.f_test_p, s.n_points, s.n_free, s.weighted,
                 s.covariance_scaled};
    for (std::size_t k : s.free_index) r.free_names.push_back(pb.params[k].name);
    r.correlation = s.correlation;
    StartsSummary& st = r.starts;
    st.n = s.starts.size();
    st.n_at_best = s.n_at_best;
    st.global_evaluations = s.global_evaluations;
    st.global_chi2 = s.global_chi2;
    st.seed = seed;
    std::vector<double> chis;
    for (const auto& sr : s.starts) {
        chis.push_back(sr.chi2);
        st.each.emplace_back(sr.origin, sr.chi2);
    }
    std::sort(chis.begin(), chis.end());
    st.chi2_best = chis.front();
    st.chi2_worst = chis.back();
    st.chi2_median = chis[chis.size() / 2];
    const double unit = s.covariance_scaled ? s.reduced_chi2 : 1.0;
    for (std::size_t k : s.free_index) {
        double mn = s.theta[k], mx = s.theta[k];
        for (const auto& sr : s.starts)
            if (sr.chi2 - s.chi2 <= 0.01 * unit) {
                mn = std::min(mn, sr.theta[k]);
                mx = std::max(mx, sr.theta[k]);
            }
        st.spread[pb.params[k].name] = {mn, mx};
    }
    r.constrained = s.constrained;
    r.warnings = s.warnings;
    r.bootstrap_n = s.bootstrap_n;
    r.bootstrap_theta = s.bootstrap_theta;
    r.y = pb.y;
    r.yfit = s.yhat;
    r.residuals = s.residuals;
    return r;
}

FitResult fit_law(const std::string& law_name, const Table& table, const FitOptions& o) {
    const LawInfo& law = find_law(law_name);
    const std::string xc = o.x_column.empty() ? law.x_column : o.x_column;
    const std::string yc = o.y_column.empty() ? law.y_column : o.y_column;
    const std::vector<double> xa = table.column(xc);
    const std::vector<double> ya = table.column(yc);
    std::vector<double> sa;
    if (!o.sigma_column.empty()) sa = table.column(o.sigma_column);

    std::vector<double> x, y, sg;
    std::vector<std::size_t> rows;
    std::vector<std::string> warnings;
    std::size_t dropped = 0, invalid = 0;
    for (std::size_t i = 0; i < xa.size(); ++i) {
        if (table.left_out_as_invalid(i, {xc, yc, o.sigma_column})) {
            ++invalid;
            continue;
        }
        std::string bad;
        if (!std::isfinite(xa[i])) bad = fmt::format("column '{}' is not a finite number", xc);
        else if (law.positive_x && !(xa[i] > 0.0))
            bad = fmt::format("column '{}' = {} but law '{}' needs x > 0 (log scale / negative power)", xc, xa[i],
                              law.name);
        else if (!std::isfinite(ya[i])) bad = fmt::format("column '{}' is not a finite number", yc);
        else if (!sa.empty() && !(std::isfinite(sa[i]) && sa[i] > 0.0))
            bad = fmt::format("column '{}' = {} is not a positive finite sigma", o.sigma_column, sa[i]);
        if (!bad.empty()) {
            if (!o.drop_nonfinite) throw FitError(fmt::format("{}: {}", table.where(i), bad));
            ++dropped;
            continue;
        }
        x.push_back(xa[i]);
        y.push_back(ya[i]);
        if (!sa.empty()) sg.push_back(sa[i]);
        rows.push_back(i);
    }
    if (dropped) warnings.push_back(fmt::format("{} rows dropped (non-finite or out-of-domain x, y or sigma)", dropped));
    if (invalid) warnings.push_back(outside_validity_warning(invalid, table.flagged_columns({xc, yc, o.sigma_column})));
    if (x.empty())
        throw FitError(fmt::format("{}: no usable rows for law '{}'{}", table.source.empty() ? "table" : table.source, law.name,
                                   invalid ? fmt::format(": {} rows were left out as beyond the model's measured validity "
                                                         "(--include-outside-validity keeps them)", invalid)
                                           : std::string()));

    Problem pb;
    pb.params = law.specs(x, y);
    auto find_param = [&](const std::string& name) -> ParamSpec& {
        for (auto& p : pb.params)
            if (p.name == name) return p;
        std::vector<std::string> names;
        for (auto& p : pb.params) names.push_back(p.name);
        throw FitError(fmt::format("law '{}' has no parameter '{}'; its parameters: {}", law.name, name,
                                   fmt::join(names, ", ")));
    };
    for (const auto& [name, lohi] : o.bounds) {
        ParamSpec& p = find_param(name);
        if (!(lohi.first < lohi.second))
            throw FitError(fmt::format("bound for '{}': need lo < hi, got {}:{}", name, lohi.first, lohi.second));
        p.lo = lohi.first;
        p.hi = lohi.second;
        p.value = std::clamp(p.value, p.lo, p.hi);
    }
    for (const auto& [name, v] : o.fixed) {
        ParamSpec& p = find_param(name);
        if (!std::isfinite(v)) throw FitError(fmt::format("fixed value for '{}' is not finite", name));
        if (p.scale == Scale::Log && !(v > 0.0))
            throw FitError(fmt::format("fixed value for '{}' must be > 0 (log-space parameter), got {}", name, v));
        p.fixed = true;
        p.value = v;
        p.lo = std::min(p.lo, v);
        p.hi = std::max(p.hi, v);
    }
    pb.y = y;
    pb.sigma = sg;
    const auto eval = law.eval;
    pb.model = [eval, xs = x](const double* th, double* out) {
        for (std::size_t i = 0; i < xs.size(); ++i) out[i] = eval(xs[i], th);
    };

    SolveOptions so;
    so.n_random_starts = o.n_random_starts;
    so.seed = o.seed;
    so.bootstrap = o.bootstrap;
    so.bootstrap_seed = o.bootstrap_seed;
    const Solution s = solve(pb, so);

    FitResult r = make_result(law.name, pb, s, o.seed);
    r.x_column = xc;
    r.y_column = yc;
    r.sigma_column = o.sigma_column;
    r.x_label = o.x_column.empty() ? law.x_label : xc;
    r.y_label = o.y_column.empty() ? law.y_label : yc;
    r.x = x;
    r.rows = rows;
    r.warnings.insert(r.warnings.begin(), warnings.begin(), warnings.end());
    return r;
}

std::vector<double> evaluate(const FitResult& r, const std::vector<double>& x) {
    std::vector<double> th;
    for (const auto& p : r.params) th.push_back(p.value);
    if (r.law.rfind("collapse:", 0) == 0 || r.law.rfind("c_solid:", 0) == 0) {  // logistic in X = A_fluid C_solid; first 4 parameters
        if (th.size() < 4) throw FitError("collapse result needs the 4 logistic parameters");
        std::vector<double> out;
        for (double v : x) out.push_back(Logistic::eval(v, th.data()));
        return out;
    }
    const LawInfo& law = find_law(r.law);
    if (th.size() != law.specs({1.0, 2.0}, {1.0, 2.0}).size())
        throw FitError(fmt::format("result has {} parameters, law '{}' needs a different number", th.size(), r.law));
    std::vector<double> out;
    out.reserve(x.size());
    for (double v : x) out.push_back(law.eval(v, th.data()));
    return out;
}

}  // namespace hca::fit
