// Forms of C_solid ranked out of sample (fit/c_solid_form.hpp): synthetic studies of 24 materials,
// each over 8 values of A_fluid (as studies/fig2-full.toml), made with a known C_solid, must give
// that form back. Tolerances: fitted exponents within 3 reported sigma of the truth (7 exponents
// tested jointly; 2 sigma would fail ~30 % of honest fits); the stress exponents sum to -1/2 to
// rounding.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>

#include "fit/c_solid_form.hpp"
#include "fit/error.hpp"
#include "synth.hpp"

namespace hca::fit::test {
namespace {

// exponents on (E, K_seed = 3 K, K_fl, sigma_c, a, phi0, b); the stress ones sum to -1/2
using Exps = std::array<double, 7>;
const Exps kElast = {1.0, -1.0, 0.0, -0.5, 1.0, 2.0 / 3.0, 1.0};
const Exps kOther = {0.5, -0.5, 0.25, -0.75, 1.5, 0.5, 0.3};
const char* kNames[] = {"young_modulus", "bulk_modulus", "fluid_bulk_modulus", "compressive_strength",
                        "biot", "porosity", "pore_pressure_factor"};

Table make_study(const Exps& e, std::uint64_t seed, double noise = 0.01) {
    Noise r(seed);
    auto logu = [&](double a, double b) { return std::exp(std::log(a) + (std::log(b) - std::log(a)) * r.uniform()); };
    Table t;
    t.columns = {"loading.strain_rate", "fluid.viscosity", "solid.permeability", "sample.width",
                 "solid.young_modulus", "solid.bulk_modulus", "solid.grain_bulk_modulus", "fluid.bulk_modulus",
                 "solid.porosity", "solid.pore_pressure_factor", "solid.compressive_strength", "strength_Pa",
                 "sigma_min_eq11_Pa"};
    std::vector<double> lnC;
    struct Mat {
        double E, K, Ks, Kfl, phi, b, sc;
    };
    std::vector<Mat> mats;
    for (int m = 0; m < 24; ++m) {
        const double E = logu(5e9, 50e9), nu = 0.15 + 0.15 * r.uniform(), a = 0.4 + 0.4 * r.uniform();
        const double K = E / (3 * (1 - 2 * nu));
        const Mat mt{E, K, K / (1 - a), 1e9 + 1.6e9 * r.uniform(), 0.08 + 0.17 * r.uniform(), 0.1 + 0.9 * r.uniform(),
                     logu(30e6, 200e6)};
        mats.push_back(mt);
        const std::array<double, 7> q = {mt.E, 3 * mt.K, mt.Kfl, mt.sc, a, mt.phi, mt.b};
        double l = 0;
        for (std::size_t j = 0; j < 7; ++j) l += e[j] * std::log(q[j]);
        lnC.push_back(l);
    }
    // place the transition of the median material at A = 1e7 Pa: x0 = 1e7 * median C
    std::vector<double> s = lnC;
    std::sort(s.begin(), s.end());
    const double lnx0 = std::log(1e7) + s[s.size() / 2];
    for (std::size_t m = 0; m < mats.size(); ++m) {
        const Mat& mt = mats[m];
        const double smin = mt.sc / (1.0 + 1.1432 * mt.b);
        for (int i = 0; i < 8; ++i) {
            const double A = std::pow(10.0, 4.0 + 6.0 * i / 7.0), ed = 25.0, eta = 1e-3, W = 0.01;
            const double k = ed * eta * mt.phi * W * W / (4 * A);
            const double f = 1.0 / (1.0 + std::exp(1.8 * (std::log(A) + lnC[m] - lnx0)));
            const double y = f + noise * r.gauss();  // normalised strength
            t.rows.push_back({ed, eta, k, W, mt.E, mt.K, mt.Ks, mt.Kfl, mt.phi, mt.b, mt.sc, smin + (mt.sc - smin) * y,
                              smin});
        }
    }
    return t;
}

const CSolidForm& form(const CSolidFormResult& r, const std::string& name) {
    for (const auto& f : r.forms)
        if (f.name == name) return f;
    throw std::runtime_error("no form " + name);
}

TEST(CSolidForm, PowerLawRecoversKnownExponents) {
    const CSolidFormResult r = rank_c_solid_forms(make_study(kOther, 21));
    std::printf("%s", format_table(r).c_str());
    ASSERT_EQ(r.forms.size(), 3u);
    EXPECT_EQ(r.n_materials, 24u);
    EXPECT_EQ(r.folds, 5);
    EXPECT_EQ(r.forms[0].name, "power_law");  // best held out
    const CSolidForm& pl = form(r, "power_law");
    EXPECT_EQ(pl.rank_bic, 1);
    double stress = 0;
    for (std::size_t j = 0; j < 7; ++j) {
        const double e = pl.exponents.at(kNames[j]), se = pl.exponent_stderr.at(kNames[j]);
        std::printf("[ c_solid ] e_%s = %.4f +- %.4f (true %.4f)\n", kNames[j], e, se, kOther[j]);
        EXPECT_TRUE(std::isfinite(se) && se > 0) << kNames[j];
        EXPECT_LE(std::abs(e - kOther[j]), 3.0 * se) << kNames[j];
        if (j < 4) stress += e;
    }
    EXPECT_NEAR(stress, -0.5, 1e-12);
    // noise 0.01 in y: the true form's held-out residual is the noise (measured 0.0096), the seed
    // readings several times worse
    EXPECT_LT(pl.cv_rms, 0.015);
    EXPECT_GT(form(r, "elast_strength").cv_rms, 2 * pl.cv_rms);
    EXPECT_NEAR(pl.fit.param("p").value, 1.8, 0.1);
}

TEST(CSolidForm, TrueSeedReadingWinsByBicAndIsNotBeatenHeldOut) {
    const CSolidFormResult r = rank_c_solid_forms(make_study(kElast, 22));
    std::printf("%s", format_table(r).c_str());
    const CSolidForm& el = form(r, "elast_strength");
    EXPECT_EQ(el.rank_bic, 1);  // the BIC penalty of 6 exponents (6 ln 192 = 32) exceeds their gain
    EXPECT_LT(el.cv_rms, form(r, "alternative").cv_rms);
    // the free form contains the truth: held out it can at best tie (overfitting costs a little)
    EXPECT_LT(std::abs(form(r, "power_law").cv_rms / el.cv_rms - 1), 0.1);
}

TEST(CSolidForm, PlateauNormalisation) {
    CSolidFormOptions o;
    o.normalize = "plateaus";
    const CSolidFormResult r = rank_c_solid_forms(make_study(kOther, 23, 0.0), o);
    // per material, the smallest A maps to 1 and the largest to 0 exactly
    for (std::size_t i = 0; i < r.y.size(); ++i) EXPECT_TRUE(r.y[i] >= -1e-12 && r.y[i] <= 1 + 1e-12) << r.y[i];
    EXPECT_EQ(r.forms[0].name, "power_law");
}

TEST(CSolidForm, BadInputIsNamed) {
    Table t = make_study(kOther, 24);
    Table no_fluid = t;
    const auto c = std::find(no_fluid.columns.begin(), no_fluid.columns.end(), "fluid.bulk_modulus");
    const auto idx = static_cast<std::size_t>(c - no_fluid.columns.begin());
    no_fluid.columns.erase(c);
    for (auto& row : no_fluid.rows) row.erase(row.begin() + static_cast<std::ptrdiff_t>(idx));
    try {
        rank_c_solid_forms(no_fluid);
        FAIL() << "no error";
    } catch (const FitError& e) {
        EXPECT_NE(std::string(e.what()).find("fluid.bulk_modulus"), std::string::npos) << e.what();
    }
    Table two = t;
    two.rows.resize(16);  // two materials
    try {
        rank_c_solid_forms(two);
        FAIL() << "no error";
    } catch (const FitError& e) {
        EXPECT_NE(std::string(e.what()).find("2 material(s)"), std::string::npos) << e.what();
    }
    CSolidFormOptions o;
    o.normalize = "bogus";
    EXPECT_THROW(rank_c_solid_forms(t, o), FitError);
}

}  // namespace
}  // namespace hca::fit::test
