#include "fit/laws.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <fmt/format.h>

#include "fit/error.hpp"

namespace hca::fit {
namespace {

struct DataSummary {
    std::vector<std::size_t> order;  // indices sorted by x
    double xmin, xmax, ymin, ymax, range;
    double y_lowx, y_highx;          // mean y over the lowest / highest tenth in x
    double x_at_ymin;
};

DataSummary summarize(const std::vector<double>& x, const std::vector<double>& y) {
    DataSummary d{};
    d.order.resize(x.size());
    std::iota(d.order.begin(), d.order.end(), std::size_t{0});
    std::stable_sort(d.order.begin(), d.order.end(), [&](std::size_t a, std::size_t b) { return x[a] < x[b]; });
    const auto [xn, xx] = std::minmax_element(x.begin(), x.end());
    const auto [yn, yx] = std::minmax_element(y.begin(), y.end());
    d.xmin = *xn;
    d.xmax = *xx;
    d.ymin = *yn;
    d.ymax = *yx;
    d.range = d.ymax - d.ymin;
    if (!(d.range > 0.0)) d.range = std::max(std::abs(d.ymax) * 0.1, 1.0);
    d.x_at_ymin = x[static_cast<std::size_t>(yn - y.begin())];
    const std::size_t m = std::max<std::size_t>(1, x.size() / 10);
    double lo = 0.0, hi = 0.0;
    for (std::size_t k = 0; k < m; ++k) {
        lo += y[d.order[k]];
        hi += y[d.order[x.size() - 1 - k]];
    }
    d.y_lowx = lo / static_cast<double>(m);
    d.y_highx = hi / static_cast<double>(m);
    return d;
}

ParamSpec level(const char* name, double lo, double hi, double guess) {
    return {name, "Pa", Scale::Linear, Kind::Level, lo, hi, std::clamp(guess, lo, hi), false};
}
ParamSpec logp(const char* name, const char* unit, double lo, double hi, double guess) {
    return {name, unit, Scale::Log, Kind::Other, lo, hi, std::clamp(guess, lo, hi), false};
}
ParamSpec expo(const char* name, double lo, double hi, double guess) {
    return {name, "1", Scale::Linear, Kind::Exponent, lo, hi, std::clamp(guess, lo, hi), false};
}

}  // namespace

// sigma = sigma_min + (sigma_max - sigma_min) / (1 + (X/x0)^p), written with exp for large arguments
double Logistic::eval(double x, const double* th) {
    const double t = th[3] * std::log(x / th[2]);
    return th[0] + (th[1] - th[0]) / (1.0 + std::exp(t));
}

std::vector<ParamSpec> Logistic::specs(const std::vector<double>& x, const std::vector<double>& y) {
    const DataSummary d = summarize(x, y);
    // x0 guess: where y crosses the middle of its two ends (sorted by x), else the geometric middle
    double x0 = std::sqrt(d.xmin * d.xmax);
    const double mid = 0.5 * (d.y_lowx + d.y_highx);
    for (std::size_t k = 1; k < d.order.size(); ++k) {
        const double a = y[d.order[k - 1]] - mid, b = y[d.order[k]] - mid;
        if (a * b <= 0.0 && a != b) {
            x0 = std::sqrt(x[d.order[k - 1]] * x[d.order[k]]);
            break;
        }
    }
    return {level("sigma_min", d.ymin - d.range, d.ymax + d.range, d.y_highx),
            level("sigma_max", d.ymin - d.range, d.ymax + d.range, d.y_lowx),
            logp("x0", "Pa", d.xmin * 1e-3, d.xmax * 1e3, x0),
            expo("p", 0.05, 50.0, 2.0)};
}

// tau_c = tau0 (1 + sigma_N / sigma_n0)^q
double Dilatancy::eval(double x, const double* th) { return th[0] * std::pow(1.0 + x / th[1], th[2]); }

std::vector<ParamSpec> Dilatancy::specs(const std::vector<double>& x, const std::vector<double>& y) {
    const DataSummary d = summarize(x, y);
    const double xs = std::max(std::abs(d.xmax), std::abs(d.xmin));
    const double top = std::max(std::abs(d.ymax), std::abs(d.ymin));
    return {level("tau0", 0.0, 10.0 * top, std::max(d.y_lowx, 1e-3 * top)),
            logp("sigma_n0", "Pa", 1e-4 * xs, 1e4 * xs, 0.5 * xs),
            expo("q", -5.0, 5.0, 0.5)};
}

// tau_c = tau0 [1 + (sigma_N / sigma_n0)^q]  (sigma_N >= 0; the power of a negative base is NaN)
double DilatancySum::eval(double x, const double* th) {
    return th[0] * (1.0 + std::pow(x / th[1], th[2]));
}

std::vector<ParamSpec> DilatancySum::specs(const std::vector<double>& x, const std::vector<double>& y) {
    const DataSummary d = summarize(x, y);
    const double xs = std::max(std::abs(d.xmax), std::abs(d.xmin));
    const double top = std::max(std::abs(d.ymax), std::abs(d.ymin));
    return {level("tau0", 0.0, 10.0 * top, std::max(0.5 * d.y_lowx, 1e-3 * top)),
            logp("sigma_n0", "Pa", 1e-4 * xs, 1e4 * xs, 0.5 * xs),
            expo("q", 0.01, 5.0, 0.5)};
}

// tau_c = tau0 + tau1 / (1 + (c1 A')^(-p)) + tau2 exp(-c2 A'), with (c1 A')^(-p) = exp(-p ln(c1 A'))
double Shear::eval(double x, const double* th) {
    const double sig = 1.0 / (1.0 + std::exp(-th[5] * std::log(th[3] * x)));
    return th[0] + th[1] * sig + th[2] * std::exp(-th[4] * x);
}

std::vector<ParamSpec> Shear::specs(const std::vector<double>& x, const std::vector<double>& y) {
    const DataSummary d = summarize(x, y);
    const double R = d.range;
    const double xv = std::clamp(d.x_at_ymin, d.xmin, d.xmax);
    return {level("tau0", d.ymin - 2.0 * R, d.ymax, d.ymin),
            level("tau1", -3.0 * R, 3.0 * R, d.y_highx - d.ymin),
            level("tau2", -3.0 * R, 3.0 * R, d.y_lowx - d.ymin),
            logp("c1", "1/Pa", 1e-3 / d.xmax, 1e3 / d.xmin, 1.0 / std::sqrt(xv * d.xmax)),
            logp("c2", "1/Pa", 1e-3 / d.xmax, 1e3 / d.xmin, 1.0 / std::sqrt(d.xmin * xv)),
            expo("p", 0.05, 20.0, 1.5)};
}

const std::vector<LawInfo>& laws() {
    static const std::vector<LawInfo> all = {
        {"logistic", "sigma = sigma_min + (sigma_max - sigma_min) / (1 + (X/x0)^p)   (eq. 13)", "a_fluid_Pa",
         "strength_Pa", "A_fluid [Pa]", "strength [Pa]", true, &Logistic::eval, &Logistic::specs},
        {"dilatancy", "tau_c = tau0 (1 + sigma_N/sigma_n0)^q   (eq. 14)", "loading.normal_stress", "strength_Pa",
         "normal stress sigma_N [Pa]", "shear strength tau_c [Pa]", false, &Dilatancy::eval, &Dilatancy::specs},
        {"dilatancy_sum", "tau_c = tau0 [1 + (sigma_N/sigma_n0)^q]   (eq. 14, second reading)",
         "loading.normal_stress", "strength_Pa", "normal stress sigma_N [Pa]", "shear strength tau_c [Pa]", false,
         &DilatancySum::eval, &DilatancySum::specs},
        {"shear", "tau_c = tau0 + tau1/(1 + (c1 A')^(-p)) + tau2 exp(-c2 A')   (eq. 15)", "a_fluid_shear_Pa",
         "strength_Pa", "A'_fluid [Pa]", "shear strength tau_c [Pa]", true, &Shear::eval, &Shear::specs},
    };
    return all;
}

std::vector<std::string> known_law_names() {
    std::vector<std::string> n;
    for (const auto& l : laws()) n.push_back(l.name);
    n.emplace_back("collapse");
    return n;
}

const LawInfo& find_law(const std::string& name) {
    for (const auto& l : laws())
        if (l.name == name) return l;
    throw FitError(fmt::format("unknown law '{}'; known laws: {}", name, fmt::join(known_law_names(), ", ")));
}

}  // namespace hca::fit
