// Bad input, degenerate data, determinism, CSV reading and the CLI. Each bad-input class checks the
// text of its message (the parts a user needs: what is wrong and what would be valid).
#include <gtest/gtest.h>

#include <fstream>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "fit/collapse.hpp"
#include "fit/error.hpp"
#include "fit/fit_cli.hpp"
#include "fit/fit_law.hpp"
#include "fit/laws.hpp"
#include "fit/report.hpp"
#include "synth.hpp"

namespace hca::fit::test {
namespace {

std::string tmp(const std::string& name) { return std::string(HCA_FIT_TEST_TMP) + "/" + name; }

Table logistic_data(std::uint64_t seed, int n = 40, double noise = 0.1e6) {
    Noise r(seed);
    const std::vector<double> x = logspace(4.0, 9.0, n);
    const double th[] = {62.8e6, 70e6, 1.5e6, 1.8};
    std::vector<double> y;
    for (double v : x) y.push_back(Logistic::eval(v, th) + noise * r.gauss());
    return xy_table("a_fluid_Pa", x, y);
}

template <class F>
std::string error_of(F&& f) {
    try {
        f();
    } catch (const FitError& e) {
        return e.what();
    }
    return "<no error>";
}

#define EXPECT_HAS(msg, part) EXPECT_NE((msg).find(part), std::string::npos) << "message: " << (msg)

TEST(BadInput, UnknownLawListsKnown) {
    const std::string m = error_of([] { (void)fit_law("sigmoid", logistic_data(1)); });
    EXPECT_HAS(m, "unknown law 'sigmoid'");
    EXPECT_HAS(m, "logistic, dilatancy, dilatancy_sum, shear, collapse");
}

TEST(BadInput, MissingColumnNamedAndColumnsListed) {
    FitOptions o;
    o.x_column = "a_fluid";
    const std::string m = error_of([&] { (void)fit_law("logistic", logistic_data(1), o); });
    EXPECT_HAS(m, "no column 'a_fluid'");
    EXPECT_HAS(m, "columns present: a_fluid_Pa, strength_Pa");
}

TEST(BadInput, TooFewPoints) {
    const std::string m = error_of([] { (void)fit_law("logistic", logistic_data(1, 4)); });
    EXPECT_HAS(m, "too few points: 4 points for 4 free parameters");
    // fixing parameters lowers the requirement
    FitOptions o;
    o.fixed = {{"sigma_min", 62.8e6}, {"sigma_max", 70e6}};
    EXPECT_NO_THROW((void)fit_law("logistic", logistic_data(1, 4), o));
}

TEST(BadInput, NonPositiveXWhereLogNeeded) {
    Table t = logistic_data(1);
    t.rows[2][0] = 0.0;
    const std::string m = error_of([&] { (void)fit_law("logistic", t); });
    EXPECT_HAS(m, "row 3");
    EXPECT_HAS(m, "needs x > 0");
}

TEST(BadInput, NonFiniteValueWithFileLine) {
    const std::string path = tmp("nonfinite.csv");
    {
        std::ofstream f(path);
        f << "a_fluid_Pa,strength_Pa\n# comment\n1e4,7e7\n1e5,\n";
    }
    const Table t = read_csv(path);
    const std::string m = error_of([&] { (void)fit_law("logistic", t); });
    EXPECT_HAS(m, path + ":4");
    EXPECT_HAS(m, "column 'strength_Pa' is not a finite number");
}

TEST(BadInput, DropNonfiniteWarns) {
    Table t = logistic_data(1);
    t.rows[5][1] = std::nan("");
    FitOptions o;
    o.drop_nonfinite = true;
    const FitResult r = fit_law("logistic", t, o);
    EXPECT_EQ(r.quality.n_points, 39u);
    ASSERT_FALSE(r.warnings.empty());
    EXPECT_HAS(r.warnings[0], "1 rows dropped");
}

TEST(BadInput, CsvErrors) {
    EXPECT_HAS(error_of([] { (void)read_csv(tmp("does_not_exist.csv")); }), "cannot open file");
    const std::string path = tmp("ragged.csv");
    {
        std::ofstream f(path);
        f << "a,b\n1,2\n3,4,5\n";
    }
    EXPECT_HAS(error_of([&] { (void)read_csv(path); }), path + ":3: 3 fields, header has 2 columns");
    const std::string empty = tmp("empty.csv");
    { std::ofstream f(empty); }
    EXPECT_HAS(error_of([&] { (void)read_csv(empty); }), "empty file");
}

TEST(BadInput, CsvQuotesAndText) {
    const std::string path = tmp("quoted.csv");
    {
        std::ofstream f(path);
        f << "\"run, id\",value\n\"r1, a\",1.5\nr2,abc\n";
    }
    const Table t = read_csv(path);
    ASSERT_EQ(t.columns.size(), 2u);
    EXPECT_EQ(t.columns[0], "run, id");
    EXPECT_DOUBLE_EQ(t.rows[0][1], 1.5);
    EXPECT_TRUE(std::isnan(t.rows[1][1]));
    EXPECT_EQ(t.where(1), path + ":3");
}

TEST(BadInput, UnknownParameterInFixOrBound) {
    FitOptions o;
    o.fixed = {{"sigma_c", 1.0}};
    const std::string m = error_of([&] { (void)fit_law("logistic", logistic_data(1), o); });
    EXPECT_HAS(m, "law 'logistic' has no parameter 'sigma_c'; its parameters: sigma_min, sigma_max, x0, p");
    FitOptions b;
    b.bounds = {{"p", {3.0, 1.0}}};
    EXPECT_HAS(error_of([&] { (void)fit_law("logistic", logistic_data(1), b); }), "need lo < hi");
    FitOptions l;
    l.fixed = {{"x0", -1.0}};
    EXPECT_HAS(error_of([&] { (void)fit_law("logistic", logistic_data(1), l); }), "must be > 0 (log-space parameter)");
}

TEST(BadInput, CliParsers) {
    EXPECT_EQ(parse_fix("sigma_min=62.8e6").second, 62.8e6);
    EXPECT_HAS(error_of([] { (void)parse_fix("sigma_min"); }), "expected name=value");
    EXPECT_HAS(error_of([] { (void)parse_fix("p=abc"); }), "'abc' is not a number");
    const auto b = parse_bound("x0=1e3:-2e9");
    EXPECT_EQ(b.second.first, 1e3);
    EXPECT_EQ(b.second.second, -2e9);
    EXPECT_HAS(error_of([] { (void)parse_bound("x0=1e3"); }), "expected name=lo:hi");
}

TEST(Degenerate, PlateauOnlyIsUnconstrained) {
    // every point on the upper plateau: x0 and sigma_min carry no information
    Noise r(5);
    const std::vector<double> x = logspace(3.0, 5.0, 30);
    std::vector<double> y;
    for (std::size_t i = 0; i < x.size(); ++i) y.push_back(70e6 + 0.1e6 * r.gauss());
    const FitResult f = fit_law("logistic", xy_table("a_fluid_Pa", x, y));
    EXPECT_FALSE(f.constrained);
    bool noise_warning = false;
    for (const auto& w : f.warnings) noise_warning = noise_warning || w.find("indistinguishable from noise") != std::string::npos;
    EXPECT_TRUE(noise_warning) << format_table(f);
    EXPECT_FALSE(to_json(f)["constrained"].get<bool>());
}

TEST(Degenerate, ConstantYIsUnconstrained) {
    const std::vector<double> x = logspace(3.0, 8.0, 20);
    const FitResult f = fit_law("logistic", xy_table("a_fluid_Pa", x, std::vector<double>(20, 70e6)));
    EXPECT_FALSE(f.constrained);
    EXPECT_HAS(f.warnings.front(), "all y values are identical");
}

TEST(Degenerate, ParameterAtBoundFlagged) {
    FitOptions o;
    o.bounds = {{"p", {0.5, 1.2}}};  // truth is 1.8
    const FitResult f = fit_law("logistic", logistic_data(2), o);
    EXPECT_TRUE(f.param("p").at_bound);
    EXPECT_FALSE(f.constrained);
}

TEST(Determinism, SameFitTwiceGivesIdenticalJson) {
    FitOptions o;
    o.bootstrap = 20;
    o.seed = 3;
    o.bootstrap_seed = 3;
    const Table t = logistic_data(9);
    const std::string a = to_json(fit_law("logistic", t, o)).dump();
    const std::string b = to_json(fit_law("logistic", t, o)).dump();
    EXPECT_EQ(a, b);
}

TEST(Fit, FixedParameterStaysAndWeightedFitIsUnscaled) {
    Table t = logistic_data(4);
    t.columns.push_back("sigma_Pa");
    for (auto& row : t.rows) row.push_back(0.1e6);
    FitOptions o;
    o.fixed = {{"sigma_min", 62.8e6}};
    o.sigma_column = "sigma_Pa";
    const FitResult r = fit_law("logistic", t, o);
    EXPECT_EQ(r.param("sigma_min").value, 62.8e6);
    EXPECT_TRUE(r.param("sigma_min").fixed);
    EXPECT_EQ(r.quality.n_free, 3u);
    EXPECT_FALSE(r.quality.covariance_scaled);
    // with the true sigma, chi2 / dof ~ 1 (37 dof: 1 +- 0.23, allow 3 sd)
    EXPECT_NEAR(r.quality.reduced_chi2, 1.0, 0.7);
    const nlohmann::json j = to_json(r);
    EXPECT_TRUE(j["parameters"]["sigma_min"]["fixed"].get<bool>());
    EXPECT_TRUE(j["parameters"]["sigma_min"]["stderr"].is_null());
    for (const char* k : {"r2", "chi2", "reduced_chi2", "aic", "bic", "n_points", "n_free"}) EXPECT_TRUE(j["quality"].contains(k)) << k;
    EXPECT_EQ(j["correlation"].size(), 3u);
}

TEST(Cli, FitWritesJsonAndBadLawExits2) {
    const std::string csv = tmp("cli.csv"), out = tmp("cli.json");
    {
        const Table t = logistic_data(6);
        std::ofstream f(csv);
        f << "a_fluid_Pa,strength_Pa\n";
        for (const auto& r : t.rows) f << fmt::format("{},{}\n", r[0], r[1]);
    }
    {
        CLI::App app;
        add_cli(app);
        std::vector<std::string> args = {"hca", "fit", "--data", csv, "--law", "logistic", "--json", out,
                                         "--fix", "p=1.8", "--bound", "x0=1e5:1e7"};
        std::vector<char*> argv;
        for (auto& a : args) argv.push_back(a.data());
        testing::internal::CaptureStdout();
        EXPECT_NO_THROW(app.parse(static_cast<int>(argv.size()), argv.data()));
        const std::string table = testing::internal::GetCapturedStdout();
        EXPECT_HAS(table, "sigma_min");
        std::ifstream in(out);
        const nlohmann::json j = nlohmann::json::parse(in);
        EXPECT_EQ(j["law"], "logistic");
        EXPECT_TRUE(j["parameters"]["p"]["fixed"].get<bool>());
    }
    {
        CLI::App app;
        add_cli(app);
        std::vector<std::string> args = {"hca", "fit", "--data", csv, "--law", "nope"};
        std::vector<char*> argv;
        for (auto& a : args) argv.push_back(a.data());
        testing::internal::CaptureStderr();
        int code = 0;
        try {
            app.parse(static_cast<int>(argv.size()), argv.data());
        } catch (const CLI::Error& e) {
            code = app.exit(e);
        }
        const std::string err = testing::internal::GetCapturedStderr();
        EXPECT_EQ(code, 2);
        EXPECT_HAS(err, "hca fit: error: --law 'nope' is not a law `hca fit` knows (allowed: logistic, dilatancy, dilatancy_sum, "
                             "shear, collapse, c_solid)");
    }
}

}  // namespace
}  // namespace hca::fit::test
