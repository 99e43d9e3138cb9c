#include "fit/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>

#include <fmt/format.h>

#include "fit/error.hpp"
#include "fit/laws.hpp"

#ifndef HCA_SOURCE_DIR
#define HCA_SOURCE_DIR "."
#endif

namespace hca::fit {
namespace {

nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

std::string value_with_error(const ParamResult& p) {
    double v = p.value, e = p.std_error;
    std::string unit = p.unit == "1" ? "" : p.unit;
    if (p.unit == "Pa" && std::abs(v) >= 1e4) {
        v /= 1e6;
        e /= 1e6;
        unit = "MPa";
    }
    if (p.fixed) return fmt::format("{} = {:.4g} {} (fixed)", p.name, v, unit);
    if (!std::isfinite(e)) return fmt::format("{} = {:.4g} {} (undetermined)", p.name, v, unit);
    return fmt::format("{} = {:.4g} ± {:.2g} {}{}", p.name, v, e, unit, p.at_bound ? " (at bound)" : "");
}

std::string shell_quote(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

nlohmann::json spec_of(const FitResult& fit, const Table& table, const PlotOptions& o, const std::string& title) {
    if (fit.x.empty() || fit.x.size() != fit.y.size()) throw FitError("plot: the fit has no data points");
    const auto [xmn, xmx] = std::minmax_element(fit.x.begin(), fit.x.end());
    const bool logx = *xmn > 0.0 && *xmx / *xmn > std::pow(10.0, 1.5);
    std::vector<double> grid(400);
    for (std::size_t i = 0; i < grid.size(); ++i) {
        const double f = static_cast<double>(i) / static_cast<double>(grid.size() - 1);
        grid[i] = logx ? std::exp(std::log(*xmn) + f * (std::log(*xmx) - std::log(*xmn))) : *xmn + f * (*xmx - *xmn);
    }
    const std::vector<double> curve = evaluate(fit, grid);
    const std::vector<double> at_points = evaluate(fit, fit.x);
    nlohmann::json j;
    j["title"] = title;
    j["x_label"] = fit.x_label.empty() ? fit.x_column : fit.x_label;
    j["y_label"] = fit.y_label.empty() ? fit.y_column : fit.y_label;
    j["y_unit"] = j["y_label"].get<std::string>().find("[Pa]") != std::string::npos ? "Pa" : "";
    j["logx"] = logx;
    nlohmann::json xs = nlohmann::json::array(), ys = nlohmann::json::array(), rs = nlohmann::json::array(),
                   ss = nlohmann::json::array();
    std::vector<double> series;
    if (!o.series_column.empty()) series = table.column(o.series_column);
    for (std::size_t i = 0; i < fit.x.size(); ++i) {
        xs.push_back(num(fit.x[i]));
        ys.push_back(num(fit.y[i]));
        rs.push_back(num(fit.y[i] - at_points[i]));
        if (!series.empty()) {
            const std::size_t row = i < fit.rows.size() ? fit.rows[i] : i;
            ss.push_back(row < series.size() ? num(series[row]) : nlohmann::json(nullptr));
        }
    }
    j["points"] = {{"x", xs}, {"y", ys}, {"residual", rs}};
    if (!series.empty()) {
        j["points"]["series"] = ss;
        j["series_label"] = o.series_column;
    }
    nlohmann::json cx = nlohmann::json::array(), cy = nlohmann::json::array();
    for (std::size_t i = 0; i < grid.size(); ++i) {
        cx.push_back(num(grid[i]));
        cy.push_back(num(curve[i]));
    }
    j["curve"] = {{"x", cx}, {"y", cy}};
    nlohmann::json legend = nlohmann::json::array();
    for (const auto& p : fit.params) legend.push_back(value_with_error(p));
    legend.push_back(fmt::format("R² = {:.4f}, n = {}", fit.quality.r2, fit.quality.n_points));
    if (!fit.constrained) legend.push_back("NOT CONSTRAINED (see warnings)");
    j["legend"] = legend;
    j["constrained"] = fit.constrained;
    return j;
}

}  // namespace

std::string python_with_matplotlib() {
    std::vector<std::string> candidates;
    if (const char* env = std::getenv("HCA_PYTHON"); env && *env) return env;
    candidates = {"python3", "/usr/bin/python3"};
    for (const auto& c : candidates) {
        const std::string probe = fmt::format("{} -c 'import matplotlib' >/dev/null 2>&1", c);
        if (std::system(probe.c_str()) == 0) return c;
    }
    throw FitError("no python3 with matplotlib found (tried python3, /usr/bin/python3; set HCA_PYTHON)");
}

nlohmann::json plot_spec(const FitResult& fit, const Table& table, const PlotOptions& o) {
    std::string title = o.title;
    if (title.empty()) {
        title = fit.law;
        try {
            title = find_law(fit.law).formula;
        } catch (const FitError&) {
        }
    }
    return spec_of(fit, table, o, title);
}

nlohmann::json plot_spec(const CollapseResult& r, const Table& table, const PlotOptions& o) {
    if (r.candidates.empty()) throw FitError("plot: collapse result has no candidates");
    const CollapseCandidate& c = r.candidates.front();
    const std::string title = o.title.empty()
                                  ? fmt::format("collapse, best C_solid: {} (rms_norm {:.3g})", c.name, c.rms_norm)
                                  : o.title;
    return spec_of(c.fit, table, o, title);
}

std::string script_path(const std::string& name) {
    if (const char* env = std::getenv("HCA_SCRIPTS_DIR"); env && *env) return std::string(env) + "/" + name;
    return std::string(HCA_SOURCE_DIR) + "/scripts/" + name;
}

std::string plot_script_path(const PlotOptions& o) {
    if (!o.script.empty()) return o.script;
    if (const char* env = std::getenv("HCA_PLOT_SCRIPT"); env && *env) return env;
    return script_path("plot_fit.py");
}

void render_plot(const nlohmann::json& spec, const PlotOptions& o) {
    const std::string json_path = o.out_prefix + ".plot.json";
    {
        std::ofstream out(json_path);
        if (!out) throw FitError(fmt::format("{}: cannot write plot data", json_path));
        out << spec.dump(1) << '\n';
    }
    const std::string script = plot_script_path(o);
    if (!std::ifstream(script)) throw FitError(fmt::format("plot script not found: {}", script));
    const std::string cmd = fmt::format("{} {} {} {}", python_with_matplotlib(), shell_quote(script),
                                        shell_quote(json_path), shell_quote(o.out_prefix));
    const int rc = std::system(cmd.c_str());
    if (rc != 0) throw FitError(fmt::format("plot script failed (status {}): {}", rc, cmd));
}

}  // namespace hca::fit
