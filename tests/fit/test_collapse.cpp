// Collapse analysis (eq. 12): synthetic runs over varied E, K, Ks, phi0, b, sigma_c, eps_dot, k generated
// with a known C_solid form must rank that form first. Tolerances: ranking is by BIC, so the true fixed
// reading must beat the 6-parameter power law by the BIC penalty (6 ln n ~ 30); we only require rank 1
// and, for the power law, fitted exponents within 3 reported sigma of the truth (3 sigma: 6 exponents
// tested jointly, so 2 sigma would fail ~25% of honest fits).
#include <gtest/gtest.h>

#include <array>
#include <cstdio>

#include "fit/collapse.hpp"
#include "fit/error.hpp"
#include "synth.hpp"

namespace hca::fit::test {
namespace {

// exponents on (E, a, phi0, K, b, sigma_c)
using Exps = std::array<double, 6>;
const Exps kElast = {1.0, 1.0, 2.0 / 3.0, -1.0, 1.0, -0.5};
const Exps kAlt = {2.0, 1.0, -1.0, -3.0, 1.0, 0.5};

Table make_runs(const Exps& e, int n, std::uint64_t seed, bool eq11 = false) {
    Noise r(seed);
    auto logu = [&](double a, double b) { return std::exp(std::log(a) + (std::log(b) - std::log(a)) * r.uniform()); };
    Table t;
    t.columns = {"loading.strain_rate", "fluid.viscosity", "solid.permeability", "sample.width",
                 "solid.young_modulus", "solid.bulk_modulus", "solid.grain_bulk_modulus", "solid.porosity",
                 "solid.pore_pressure_factor", "solid.compressive_strength", "strength_Pa"};
    if (eq11) t.columns.push_back("sigma_min_eq11_Pa");
    std::vector<std::vector<double>> rows;
    std::vector<double> lnX;
    for (int i = 0; i < n; ++i) {
        const double ed = std::pow(10.0, -1.0 + (i % 3)), eta = 1e-3, W = 0.01;
        const double k = logu(1e-19, 1e-13), E = logu(8e9, 30e9), K = logu(6e9, 20e9), Ks = logu(30e9, 60e9);
        const double phi = logu(0.05, 0.3), b = logu(0.1, 1.0), sc = logu(40e6, 120e6);
        const double a = 1.0 - K / Ks;
        const double A = ed * eta * phi * W * W / (4.0 * k);
        const std::array<double, 6> z = {E, a, phi, K, b, sc};
        double l = std::log(A);
        for (int j = 0; j < 6; ++j) l += e[static_cast<std::size_t>(j)] * std::log(z[static_cast<std::size_t>(j)]);
        lnX.push_back(l);
        rows.push_back({ed, eta, k, W, E, K, Ks, phi, b, sc, 0.0});
        if (eq11) rows.back().push_back(sc / (1.0 + 1.1432 * b));  // eq. 11 base-material bracket, per run
    }
    std::vector<double> sorted = lnX;
    std::sort(sorted.begin(), sorted.end());
    const double lnx0 = sorted[sorted.size() / 2];  // transition in the middle of the runs
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const double f = 1.0 / (1.0 + std::exp(1.8 * (lnX[i] - lnx0)));
        if (eq11) {
            const double sc = rows[i][9], smin = rows[i][11];
            rows[i][10] = smin + (sc - smin) * f + 0.3e6 * r.gauss();
        } else {
            rows[i][10] = 35e6 + 35e6 * f + 0.3e6 * r.gauss();
        }
    }
    t.rows = rows;
    return t;
}

void print(const CollapseResult& r) {
    for (std::size_t k = 0; k < r.candidates.size(); ++k)
        std::printf("[ collapse ] %zu %-15s rms_norm %.4g delta_bic %.4g\n", k + 1, r.candidates[k].name.c_str(),
                    r.candidates[k].rms_norm, r.candidates[k].delta_bic);
}

TEST(Collapse, RanksBestReadingFirst) {
    const CollapseResult r = collapse(make_runs(kElast, 150, 11));
    print(r);
    ASSERT_EQ(r.candidates.size(), 3u);
    EXPECT_EQ(r.candidates[0].name, "elast_strength");
    EXPECT_EQ(r.normalization, "none");
    // noise 0.3 MPa over a 35 MPa range: the true form collapses to ~1% of the range
    EXPECT_LT(r.candidates[0].rms_norm, 0.015);
    const auto& pl = *std::find_if(r.candidates.begin(), r.candidates.end(), [](auto& c) { return c.name == "power_law"; });
    EXPECT_LT(pl.sigmas_from.at("elast_strength"), 3.5);
    EXPECT_GT(pl.sigmas_from.at("alternative"), 5.0);
}

TEST(Collapse, RanksAlternativeFirstWhenTrue) {
    const CollapseResult r = collapse(make_runs(kAlt, 150, 12));
    print(r);
    EXPECT_EQ(r.candidates[0].name, "alternative");
    EXPECT_EQ(r.candidates.back().name, "elast_strength");
}

TEST(Collapse, PowerLawFindsOtherExponents) {
    const Exps truth = {0.5, 0.0, 1.0, 0.0, 1.0, -1.0};
    const CollapseResult r = collapse(make_runs(truth, 150, 13));
    print(r);
    ASSERT_EQ(r.candidates[0].name, "power_law");
    const auto& c = r.candidates[0];
    const char* names[] = {"young_modulus", "biot", "porosity", "bulk_modulus", "pore_pressure_factor",
                           "compressive_strength"};
    for (std::size_t j = 0; j < 6; ++j) {
        const double e = c.exponents.at(names[j]), se = c.exponent_stderr.at(names[j]);
        std::printf("[ collapse ] e_%s = %.4f +- %.4f (true %.4f)\n", names[j], e, se, truth[j]);
        EXPECT_LE(std::abs(e - truth[j]), 3.0 * se) << names[j];
    }
}

TEST(Collapse, Eq11Normalization) {
    const CollapseResult r = collapse(make_runs(kElast, 150, 14, true));
    print(r);
    EXPECT_EQ(r.normalization, "eq11");
    EXPECT_EQ(r.candidates[0].name, "elast_strength");
    // normalized strength runs 0..1: fitted plateaus near 0 and 1 (noise 0.3 MPa / ~25 MPa -> ~0.01)
    EXPECT_NEAR(r.candidates[0].fit.param("sigma_min").value, 0.0, 0.02);
    EXPECT_NEAR(r.candidates[0].fit.param("sigma_max").value, 1.0, 0.02);
}

TEST(Collapse, MissingColumnsAreNamed) {
    Table t = make_runs(kElast, 20, 15);
    std::string renamed("E");
    std::swap(t.columns[4], renamed);  // rename solid.young_modulus
    try {
        (void)collapse(t);
        FAIL() << "expected FitError";
    } catch (const FitError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("solid.young_modulus"), std::string::npos) << m;
        EXPECT_NE(m.find("columns present:"), std::string::npos) << m;
        EXPECT_NE(m.find("solid.bulk_modulus"), std::string::npos) << m;  // listed among the present ones
    }
}

}  // namespace
}  // namespace hca::fit::test
