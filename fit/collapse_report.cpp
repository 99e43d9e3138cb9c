// JSON and table output of the collapse analysis.
#include <cmath>

#include <fmt/format.h>

#include "fit/collapse.hpp"
#include "fit/report.hpp"

namespace hca::fit {

namespace {
nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
}  // namespace

nlohmann::json to_json(const CollapseResult& r) {
    nlohmann::json j;
    j["law"] = "collapse";
    j["normalization"] = r.normalization;
    j["y_column"] = r.y_column;
    j["a_fluid_source"] = r.a_fluid_source;
    j["measure"] = "rms_norm = sqrt(chi2/(n - n_free)) / (max y - min y) of the best logistic (eq. 13) in "
                   "X = A_fluid C_solid; ranked by BIC";
    nlohmann::json cs = nlohmann::json::array();
    for (std::size_t k = 0; k < r.candidates.size(); ++k) {
        const auto& c = r.candidates[k];
        nlohmann::json e = nlohmann::json::object(), es = nlohmann::json::object(), sf = nlohmann::json::object();
        for (const auto& [n, v] : c.exponents) e[n] = num(v);
        for (const auto& [n, v] : c.exponent_stderr) es[n] = num(v);
        for (const auto& [n, v] : c.sigmas_from) sf[n] = num(v);
        nlohmann::json cj = {{"rank", k + 1},
                             {"name", c.name},
                             {"formula", c.formula},
                             {"rms_norm", num(c.rms_norm)},
                             {"bic", num(c.fit.quality.bic)},
                             {"delta_bic", num(c.delta_bic)},
                             {"r2", num(c.fit.quality.r2)},
                             {"exponents", e},
                             {"fit", to_json(c.fit)}};
        if (!es.empty()) cj["exponent_stderr"] = es;
        if (!sf.empty()) cj["max_sigmas_from_reading"] = sf;
        cs.push_back(cj);
    }
    j["candidates"] = cs;
    j["best"] = r.candidates.empty() ? "" : r.candidates.front().name;
    j["n_points"] = r.y.size();
    j["warnings"] = r.warnings;
    return j;
}

std::string format_table(const CollapseResult& r) {
    std::string out = fmt::format("collapse of {} runs onto eq. 13 in X = A_fluid C_solid (y = {}{}; A_fluid {})\n",
                                  r.y.size(), r.y_column, r.normalization == "eq11" ? ", normalized with eq. 11" : "",
                                  r.a_fluid_source);
    out += fmt::format("{:<4} {:<16} {:>10} {:>11} {:>9} {:>6}  {}\n", "rank", "C_solid", "rms_norm", "delta_BIC",
                       "R2", "free", "constrained");
    for (std::size_t k = 0; k < r.candidates.size(); ++k) {
        const auto& c = r.candidates[k];
        out += fmt::format("{:<4} {:<16} {:>10.4g} {:>11.4g} {:>9.5f} {:>6}  {}\n", k + 1, c.name, c.rms_norm,
                           c.delta_bic, c.fit.quality.r2, c.fit.quality.n_free, c.fit.constrained ? "yes" : "NO");
    }
    for (const auto& c : r.candidates) {
        out += fmt::format("  {}: C_solid = {}\n", c.name, c.formula);
        if (!c.exponent_stderr.empty()) {
            out += "    exponents:";
            for (const auto& [n, v] : c.exponents) {
                const auto it = c.exponent_stderr.find(n);
                out += fmt::format(" {}={:.4g}+-{:.2g}", n, v, it == c.exponent_stderr.end() ? 0.0 : it->second);
            }
            out += "\n";
            for (const auto& [n, v] : c.sigmas_from)
                out += fmt::format("    reading '{}' lies {:.3g} stderr away (largest over exponents)\n", n, v);
        }
        out += fmt::format("    sigma_min={:.6g} sigma_max={:.6g} x0={:.6g} p={:.4g}\n", c.fit.param("sigma_min").value,
                           c.fit.param("sigma_max").value, c.fit.param("x0").value, c.fit.param("p").value);
        for (const auto& w : c.fit.warnings) out += fmt::format("    warning: {}\n", w);
    }
    for (const auto& w : r.warnings) out += fmt::format("warning: {}\n", w);
    return out;
}

}  // namespace hca::fit
