#include "fit/report.hpp"

#include <cmath>

#include <fmt/format.h>

#include "fit/error.hpp"
#include "fit/laws.hpp"

namespace hca::fit {

namespace {
nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
double get_num(const nlohmann::json& j, const char* k) {
    return j.contains(k) && j[k].is_number() ? j[k].get<double>() : std::nan("");
}
}  // namespace

nlohmann::json to_json(const FitResult& r) {
    nlohmann::json j;
    j["law"] = r.law;
    nlohmann::json ps = nlohmann::json::object(), bounds = nlohmann::json::object();
    for (const auto& p : r.params) {
        ps[p.name] = {{"value", num(p.value)}, {"stderr", num(p.std_error)}, {"fixed", p.fixed}, {"at_bound", p.at_bound}};
        bounds[p.name] = {num(p.lo), num(p.hi)};
    }
    j["parameters"] = ps;
    const Quality& q = r.quality;
    j["quality"] = {{"r2", num(q.r2)},     {"chi2", num(q.chi2)},         {"reduced_chi2", num(q.reduced_chi2)},
                    {"aic", num(q.aic)},   {"bic", num(q.bic)},           {"n_points", q.n_points},
                    {"n_free", q.n_free}};
    nlohmann::json corr = nlohmann::json::object();
    for (std::size_t a = 0; a < r.free_names.size(); ++a)
        for (std::size_t b = 0; b < r.free_names.size(); ++b) corr[r.free_names[a]][r.free_names[b]] = num(r.correlation[a][b]);
    j["correlation"] = corr;
    const StartsSummary& s = r.starts;
    nlohmann::json spread = nlohmann::json::object(), each = nlohmann::json::array();
    for (const auto& [name, mm] : s.spread) spread[name] = {{"min", num(mm.first)}, {"max", num(mm.second)}};
    for (const auto& [origin, chi2] : s.each) each.push_back({{"origin", origin}, {"chi2", num(chi2)}});
    j["starts"] = {{"n", s.n},
                   {"n_at_best", s.n_at_best},
                   {"seed", s.seed},
                   {"global", {{"algorithm", "NLopt GN_DIRECT_L"}, {"evaluations", s.global_evaluations},
                               {"chi2", num(s.global_chi2)}}},
                   {"local", "GSL multifit_nlinear trust region, Levenberg-Marquardt"},
                   {"chi2", {{"best", num(s.chi2_best)}, {"median", num(s.chi2_median)}, {"worst", num(s.chi2_worst)}}},
                   {"spread_at_best", spread},
                   {"each", each}};
    j["constrained"] = r.constrained;
    j["warnings"] = r.warnings;
    j["bounds"] = bounds;
    j["columns"] = {{"x", r.x_column}, {"y", r.y_column}, {"sigma", r.sigma_column}};
    j["checks"] = {{"f_test_p", num(q.f_test_p)},
                   {"weighted", q.weighted},
                   {"stderr_method", q.covariance_scaled ? "Jacobian covariance scaled by reduced chi2 (lmfit default)"
                                                         : "Jacobian covariance with the given sigma (not scaled)"}};
    if (r.bootstrap_n > 0) {
        nlohmann::json b = nlohmann::json::object();
        for (const auto& p : r.params)
            if (p.bootstrap)
                b[p.name] = {{"lo95", num(p.bootstrap->lo)}, {"hi95", num(p.bootstrap->hi)}, {"std", num(p.bootstrap->std)}};
        j["bootstrap"] = {{"n", r.bootstrap_n}, {"parameters", b}};
    }
    return j;
}

FitResult result_from_json(const nlohmann::json& j) {
    if (!j.is_object() || !j.contains("law") || !j.contains("parameters"))
        throw FitError("fit JSON: expected an object with 'law' and 'parameters'");
    FitResult r;
    r.law = j["law"].get<std::string>();
    const auto& ps = j["parameters"];
    // keep the law's parameter order when the law is known
    std::vector<std::string> order;
    try {
        for (const auto& s : find_law(r.law).specs({1.0, 2.0}, {1.0, 2.0})) order.push_back(s.name);
    } catch (const FitError&) {
        for (auto it = ps.begin(); it != ps.end(); ++it) order.push_back(it.key());
    }
    for (const auto& name : order) {
        if (!ps.contains(name)) throw FitError(fmt::format("fit JSON: parameter '{}' missing", name));
        const auto& p = ps[name];
        ParamResult pr;
        pr.name = name;
        pr.value = get_num(p, "value");
        pr.std_error = get_num(p, "stderr");
        pr.fixed = p.value("fixed", false);
        pr.at_bound = p.value("at_bound", false);
        r.params.push_back(pr);
    }
    if (j.contains("quality")) {
        const auto& q = j["quality"];
        r.quality.r2 = get_num(q, "r2");
        r.quality.chi2 = get_num(q, "chi2");
        r.quality.reduced_chi2 = get_num(q, "reduced_chi2");
        r.quality.n_points = q.value("n_points", std::size_t{0});
        r.quality.n_free = q.value("n_free", std::size_t{0});
    }
    r.constrained = j.value("constrained", false);
    if (j.contains("warnings")) r.warnings = j["warnings"].get<std::vector<std::string>>();
    return r;
}

std::string format_table(const FitResult& r) {
    std::string out;
    std::string formula;
    try {
        formula = find_law(r.law).formula;
    } catch (const FitError&) {
    }
    out += fmt::format("law: {}   {}\n", r.law, formula);
    if (!r.x_column.empty())
        out += fmt::format("data: x = {}, y = {}{}\n", r.x_column, r.y_column,
                           r.sigma_column.empty() ? "" : ", sigma = " + r.sigma_column);
    out += fmt::format("{:<14} {:>14} {:>12} {:>9}  {}\n", "parameter", "value", "stderr", "rel.", "note");
    for (const auto& p : r.params) {
        const double rel = std::abs(p.std_error / p.value);
        std::string note = p.fixed ? "fixed" : (p.at_bound ? "AT BOUND" : "");
        if (p.log_space) note += note.empty() ? "log space" : ", log space";
        if (p.bootstrap)
            note += fmt::format("{}95% boot [{:.5g}, {:.5g}]", note.empty() ? "" : "; ", p.bootstrap->lo, p.bootstrap->hi);
        out += fmt::format("{:<14} {:>14.6g} {:>12} {:>9}  {} {}\n", p.name, p.value,
                           p.fixed ? "-" : fmt::format("{:.3g}", p.std_error),
                           p.fixed || !std::isfinite(rel) ? "-" : fmt::format("{:.2g}%", 100.0 * rel), p.unit, note);
    }
    const Quality& q = r.quality;
    out += fmt::format("points {}, free {}; chi2 {:.6g}, reduced chi2 {:.6g}, R2 {:.6f}, AIC {:.4g}, BIC {:.4g}\n",
                       q.n_points, q.n_free, q.chi2, q.reduced_chi2, q.r2, q.aic, q.bic);
    out += fmt::format("stderr: {}\n", q.covariance_scaled ? "Jacobian covariance x reduced chi2 (no sigma given)"
                                                          : "Jacobian covariance, sigma as given");
    out += fmt::format("starts: {} ({} at the best chi2), DIRECT-L {} evaluations, chi2 best {:.6g} worst {:.6g}\n",
                       r.starts.n, r.starts.n_at_best, r.starts.global_evaluations, r.starts.chi2_best,
                       r.starts.chi2_worst);
    if (r.free_names.size() > 1) {
        out += "correlation:\n";
        out += fmt::format("{:<14}", "");
        for (const auto& n : r.free_names) out += fmt::format(" {:>9.9}", n);
        out += "\n";
        for (std::size_t a = 0; a < r.free_names.size(); ++a) {
            out += fmt::format("{:<14}", r.free_names[a]);
            for (std::size_t b = 0; b < r.free_names.size(); ++b) out += fmt::format(" {:>9.4f}", r.correlation[a][b]);
            out += "\n";
        }
    }
    out += fmt::format("constrained: {}\n", r.constrained ? "yes" : "NO");
    for (const auto& w : r.warnings) out += fmt::format("warning: {}\n", w);
    return out;
}

}  // namespace hca::fit
