#pragma once
// Seeded synthetic data for the fit tests (portable Gaussian noise: mt19937_64 + Box-Muller).
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "fit/table.hpp"

namespace hca::fit::test {

class Noise {
public:
    explicit Noise(std::uint64_t seed) : rng_(seed) {}
    double uniform() { return (static_cast<double>(rng_() >> 11) + 0.5) * 0x1.0p-53; }
    double gauss() {
        const double u1 = uniform(), u2 = uniform();
        return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
    }
private:
    std::mt19937_64 rng_;
};

inline std::vector<double> logspace(double a, double b, int n) {
    std::vector<double> v;
    for (int i = 0; i < n; ++i) v.push_back(std::pow(10.0, a + (b - a) * i / (n - 1)));
    return v;
}

inline Table xy_table(const std::string& xname, const std::vector<double>& x, const std::vector<double>& y) {
    Table t;
    t.columns = {xname, "strength_Pa"};
    for (std::size_t i = 0; i < x.size(); ++i) t.rows.push_back({x[i], y[i]});
    return t;
}

}  // namespace hca::fit::test
