// Each factor kind expands to the right points (counts and values); factors multiply; derived
// settings and expressions. Values compared exactly where they are copied from the file, and to
// 1e-12 relative where computed (linspace/logspace/derived: a few rounding steps of double).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <set>

#include "study_helpers.hpp"
#include "sweep/design.hpp"
#include "sweep/expr.hpp"

using namespace hca;
using namespace hca::sweep;
using hca::sweep::test::write_study;

namespace {
Design expand_text(const std::string& name, const std::string& body) {
  return expand(read_study(write_study(name, body)));
}
double val(const Point& p, const std::string& k) { return p.values.at(k).get<double>(); }
}  // namespace

TEST(Expr, ArithmeticAndPrecedence) {
  auto e = Expr::parse("2 + 3 * 4 ^ 2 / (1 + 1) - -1");
  EXPECT_DOUBLE_EQ(e.eval([](const std::string&) { return 0.0; }), 2 + 3 * 16 / 2.0 + 1);
  auto f = Expr::parse("sqrt(a.b) * max(x, 2) + log10(100)");
  EXPECT_EQ(f.names(), (std::set<std::string>{"a.b", "x"}));
  EXPECT_DOUBLE_EQ(f.eval([](const std::string& n) { return n == "a.b" ? 9.0 : 1.0; }), 3 * 2 + 2);
  EXPECT_THROW(Expr::parse("1 +"), std::invalid_argument);
  EXPECT_THROW(Expr::parse("foo(1)"), std::invalid_argument);
  EXPECT_THROW(Expr::parse("(1"), std::invalid_argument);
}

TEST(Expr, DottedNamesSignsAndFunctions) {
  auto look = [](const std::string& n) {
    if (n == "sample.width") return 0.01;
    if (n == "loading.strain_rate") return 12.5;
    if (n == "a_fluid") return 4e6;
    throw std::out_of_range(n);
  };
  auto e = Expr::parse("loading.strain_rate * 1e-3 * sample.width^2 / (4 * a_fluid)");
  EXPECT_EQ(e.names(), (std::set<std::string>{"a_fluid", "loading.strain_rate", "sample.width"}));
  EXPECT_EQ(e.eval(look), 12.5 * 1e-3 * (0.01 * 0.01) / (4 * 4e6));  // same IEEE operations
  EXPECT_EQ(e.offset_of("sample.width"), 29u);
  const auto num = [](const char* s) {
    return Expr::parse(s).eval([](const std::string&) { return 0.0; });
  };
  EXPECT_EQ(num("2^3^2"), 512);  // right-associative
  EXPECT_EQ(num("-2^2"), 4);     // a sign binds tighter than ^
  EXPECT_EQ(num("2^-1"), 0.5);
  EXPECT_EQ(num("2 * -3 + +1"), -5);
  EXPECT_DOUBLE_EQ(num("log(exp(2)) + log10(1000) + abs(-1) + sqrt(16)"), 2 + 3 + 1 + 4);
  EXPECT_EQ(num("pow(2, 10) + min(1, 2) + max(1, 2)"), 1024 + 1 + 2);
  EXPECT_TRUE(std::isinf(num("1 / 0")));
  // No built-in constants: pi and _pi are names like any other.
  EXPECT_EQ(Expr::parse("2 * _pi + pi").names(), (std::set<std::string>{"_pi", "pi"}));
  EXPECT_THROW(e.eval([](const std::string&) -> double { throw std::out_of_range("x"); }),
               std::out_of_range);
}

TEST(Expr, ErrorsNameTheCharacter) {
  auto err = [](const std::string& s) -> std::pair<std::size_t, std::string> {
    try {
      Expr::parse(s);
    } catch (const ExprError& e) {
      return {e.offset, e.what()};
    }
    return {std::string::npos, "no error"};
  };
  EXPECT_EQ(err("sample.width / (10"),
            (std::pair<std::size_t, std::string>{
                18, "expected ')' at character 19 of \"sample.width / (10\""}));
  EXPECT_EQ(err("1 +").first, 3u);
  EXPECT_EQ(err("2 * foo(1)").first, 4u);
  EXPECT_NE(err("2 * foo(1)").second.find("unknown function 'foo'"), std::string::npos);
  EXPECT_NE(err("min(1, 2, 3)").second.find("min() takes 2 arguments"), std::string::npos);
  EXPECT_EQ(err("1 < 2").first, 2u);  // muParser extras are not part of the grammar
  EXPECT_EQ(err("x = 3").first, 2u);
  EXPECT_EQ(err("1 ? 2 : 3").first, 2u);
  EXPECT_EQ(err("1, 2").first, 1u);
  EXPECT_EQ(err("sample.width)").first, 12u);
  EXPECT_NE(err("- -x").second.find("two signs in a row"), std::string::npos);
  EXPECT_EQ(err("").first, 0u);
}

TEST(Expand, NoFactorsIsOnePoint) {
  const auto d = expand_text("none", "");
  ASSERT_EQ(d.points.size(), 1u);
  EXPECT_EQ(d.run_points.size(), 1u);
}

TEST(Expand, GridValuesLinspaceLogspace) {
  auto d = expand_text("grid", R"X(
[[factor]]
kind = "grid"
key = "loading.strain_rate"
values = [10, 20.5, 1e2]
)X");
  ASSERT_EQ(d.points.size(), 3u);
  EXPECT_EQ(val(d.points[0], "loading.strain_rate"), 10);
  EXPECT_EQ(val(d.points[1], "loading.strain_rate"), 20.5);
  EXPECT_EQ(val(d.points[2], "loading.strain_rate"), 100);
  d = expand_text("lin", "[[factor]]\nkind = \"grid\"\nkey = \"solid.porosity\"\nlinspace = [0.1, 0.3, 5]\n");
  ASSERT_EQ(d.points.size(), 5u);
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(val(d.points[i], "solid.porosity"), 0.1 + 0.05 * i, 1e-12);
  EXPECT_EQ(val(d.points[4], "solid.porosity"), 0.3);  // exact end point
  d = expand_text("log", "[[factor]]\nkind = \"grid\"\nkey = \"loading.strain_rate\"\nlogspace = [1, 1000, 4]\n");
  ASSERT_EQ(d.points.size(), 4u);
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(val(d.points[i], "loading.strain_rate"), std::pow(10.0, i), 1e-12 * std::pow(10.0, i));
}

TEST(Expand, ZipVariesTogether) {
  const auto d = expand_text("zip", R"X(
[[factor]]
kind = "zip"
values = { "solid.young_modulus" = [10e9, 15e9, 20e9], "solid.bulk_modulus" = [8e9, 12.5e9, 16e9] }
)X");
  ASSERT_EQ(d.points.size(), 3u);
  EXPECT_EQ(val(d.points[1], "solid.young_modulus"), 15e9);
  EXPECT_EQ(val(d.points[1], "solid.bulk_modulus"), 12.5e9);
  EXPECT_EQ(val(d.points[2], "solid.bulk_modulus"), 16e9);
}

TEST(Expand, PointListsInlineAndCsv) {
  auto d = expand_text("pts", R"X(
[[factor]]
kind = "points"
keys = ["loading.strain_rate", "scene.plane"]
values = [[50, "stress"], [70, "strain"]]
)X");
  ASSERT_EQ(d.points.size(), 2u);
  EXPECT_EQ(d.points[1].values.at("scene.plane"), "strain");
  EXPECT_EQ(val(d.points[1], "loading.strain_rate"), 70);
  const auto path = write_study("csv", "[[factor]]\nkind = \"points\"\ncsv = \"p.csv\"\n");
  std::ofstream(std::filesystem::path(path).parent_path() / "p.csv")
      << "# rate and porosity\nloading.strain_rate, solid.porosity\n50,0.1\n60,0.15\n\n70,0.2\n";
  d = expand(read_study(path));
  ASSERT_EQ(d.points.size(), 3u);
  EXPECT_EQ(val(d.points[2], "loading.strain_rate"), 70);
  EXPECT_EQ(val(d.points[1], "solid.porosity"), 0.15);
}

TEST(Expand, LatinHypercubeStratifiesEachDimension) {
  const std::string body = R"X(
[[factor]]
kind = "lhs"
n = 8
seed = 42
ranges = { "solid.porosity" = [0.05, 0.25], "solid.permeability" = [1e-16, 1e-14, "log"] }
)X";
  const auto d = expand_text("lhs", body);
  ASSERT_EQ(d.points.size(), 8u);
  std::set<int> strata_phi, strata_k;
  for (const auto& p : d.points) {
    const double u = (val(p, "solid.porosity") - 0.05) / 0.2;
    const double v = std::log(val(p, "solid.permeability") / 1e-16) / std::log(100.0);
    ASSERT_GE(u, 0);
    ASSERT_LT(u, 1);
    strata_phi.insert(int(u * 8));
    strata_k.insert(int(v * 8));
  }
  EXPECT_EQ(strata_phi.size(), 8u);  // one point per stratum in each dimension
  EXPECT_EQ(strata_k.size(), 8u);
  const auto again = expand_text("lhs2", body);
  EXPECT_EQ(again.hash, d.hash);  // same seed, same points
  std::string other = body;
  other.replace(other.find("seed = 42"), 9, "seed = 43");
  EXPECT_NE(expand_text("lhs3", other).hash, d.hash);
}

TEST(Expand, SobolInRangeAndSeeded) {
  const std::string body = R"X(
[[factor]]
kind = "sobol"
n = 16
ranges = { "solid.porosity" = [0.1, 0.2], "loading.strain_rate" = [50, 150] }
)X";
  const auto d = expand_text("sobol", body);
  ASSERT_EQ(d.points.size(), 16u);
  std::set<double> seen;
  for (const auto& p : d.points) {
    EXPECT_GE(val(p, "solid.porosity"), 0.1);
    EXPECT_LE(val(p, "solid.porosity"), 0.2);
    seen.insert(val(p, "loading.strain_rate"));
  }
  EXPECT_EQ(seen.size(), 16u);
  // The first 16 Sobol points hit every 1/16 stratum of each coordinate exactly once.
  std::set<int> strata;
  for (double r : seen) strata.insert(int((r - 50) / 100 * 16));
  EXPECT_EQ(strata.size(), 16u);
  EXPECT_NE(expand_text("sobol2", body + "seed = 7\n").hash, d.hash);
}

TEST(Expand, ReplicatesVaryTheSeed) {
  auto d = expand_text("rep", "[[factor]]\nkind = \"replicates\"\nn = 3\nfirst_seed = 5\n");
  ASSERT_EQ(d.points.size(), 3u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(d.points[i].values.at("scene.seed").get<std::int64_t>(), 5 + i);
  EXPECT_EQ(d.run_points.size(), 3u);  // distinct seeds, distinct runs
  d = expand_text("rep2", "[[factor]]\nkind = \"replicates\"\nseeds = [11, 3]\n");
  EXPECT_EQ(d.points[1].scene.seed, 3u);
}

TEST(Expand, FactorsMultiplyFirstOutermost) {
  const auto d = expand_text("product", R"X(
[[factor]]
kind = "grid"
key = "loading.strain_rate"
values = [50, 60, 70]
[[factor]]
kind = "zip"
values = { "solid.young_modulus" = [10e9, 15e9], "solid.bulk_modulus" = [8e9, 12.5e9] }
[[factor]]
kind = "replicates"
n = 2
)X");
  ASSERT_EQ(d.points.size(), 12u);
  EXPECT_EQ(d.columns, (std::vector<std::string>{"loading.strain_rate", "solid.bulk_modulus",
                                                 "solid.young_modulus", "scene.seed"}));
  EXPECT_EQ(val(d.points[0], "loading.strain_rate"), 50);
  EXPECT_EQ(val(d.points[3], "loading.strain_rate"), 50);
  EXPECT_EQ(val(d.points[4], "loading.strain_rate"), 60);
  EXPECT_EQ(val(d.points[2], "solid.young_modulus"), 15e9);
  EXPECT_EQ(d.points[1].values.at("scene.seed").get<int>(), 2);
  std::set<std::string> ids;
  for (const auto& p : d.points) ids.insert(p.run_id);
  EXPECT_EQ(ids.size(), 12u);
}

TEST(Expand, DerivedSettingsWithVariables) {
  // Fig. 1 style: choose k so that A_fluid = rate eta phi0 W^2 / (4 k) takes given values at each
  // rate (eta = 1e-3 written as a constant: the dry test scene has no [fluid] table).
  const auto d = expand_text("derived", R"X(
[variables]
a_fluid = "A_fluid (Pa)"
w_over_d = "W/d"
[[factor]]
kind = "grid"
key = "loading.strain_rate"
values = [50, 100]
[[factor]]
kind = "grid"
key = "a_fluid"
values = [1e6, 1e7]
[[factor]]
kind = "grid"
key = "w_over_d"
values = [8]
[derive]
"solid.permeability" = "loading.strain_rate * 1e-3 * solid.porosity * sample.width^2 / (4 * a_fluid)"
"sample.element_size" = "sample.width / w_over_d"
)X");
  ASSERT_EQ(d.points.size(), 4u);
  for (const auto& p : d.points) {
    const double rate = val(p, "loading.strain_rate"), a = val(p, "a_fluid");
    const double k = rate * 1e-3 * 0.1 * 0.01 * 0.01 / (4 * a);  // porosity default 0.1, W = 0.01
    EXPECT_NEAR(p.scene.solid.permeability_m2, k, 1e-12 * k);
    EXPECT_NEAR(val(p, "solid.permeability"), k, 1e-12 * k);
    EXPECT_NEAR(p.scene.element_size_m, 0.01 / 8, 1e-15);
  }
  // Derived keys come last, in dependency order (ties in key order).
  ASSERT_EQ(d.columns.size(), 5u);
  EXPECT_EQ(d.columns[3], "sample.element_size");
  EXPECT_EQ(d.columns[4], "solid.permeability");
}

TEST(Expand, ErrorsNameFileLineAndKey) {
  try {
    expand_text("err", "[[factor]]\nkind = \"grid\"\nkey = \"solid.porosity\"\nvalues = [0.1, -2]\n");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key, "solid.porosity");
    EXPECT_EQ(e.where.line, 5);
    EXPECT_NE(std::string(e.what()).find("out of range"), std::string::npos);
  }
}
