// Bad input stops at the edge with a message naming file, line, key, value and what is allowed.
#include <gtest/gtest.h>

#include <fstream>

#include "engine/params.hpp"
#include "engine/scene.hpp"

using namespace hca;

namespace {
std::string write(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() +
                           ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_" + name;
  std::ofstream(path) << text;
  return path;
}
std::string error_of(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    ParamSet p = read_scene_file(write("scene.toml", text));
    for (const auto& s : sets) apply_override(p, s, "--set " + s);
    resolve_scene(p);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(BadInput, UnknownKeyNamesFileLineKeyAndTable) {
  const auto m = error_of("[solid]\nyoung_modulus = 15e9\nyoungs_modulus = 15e9\n");
  EXPECT_NE(m.find("_scene.toml:3:"), std::string::npos) << m;
  EXPECT_NE(m.find("solid.youngs_modulus"), std::string::npos) << m;
  EXPECT_NE(m.find("unknown key"), std::string::npos) << m;
  EXPECT_NE(m.find("solid.young_modulus"), std::string::npos) << m;  // suggestions
}

TEST(BadInput, UnknownTable) {
  const auto m = error_of("[solids]\n");
  EXPECT_NE(m.find("unknown table"), std::string::npos) << m;
}

TEST(BadInput, WrongType) {
  const auto m = error_of("[loading]\nstrain_rate = \"fast\"\n");
  EXPECT_NE(m.find(":2:"), std::string::npos) << m;
  EXPECT_NE(m.find("loading.strain_rate = \"fast\""), std::string::npos) << m;
  EXPECT_NE(m.find("expected a number"), std::string::npos) << m;
}

TEST(BadInput, NonPositiveRate) {
  const auto m = error_of("[loading]\nstrain_rate = -1.0\n");
  EXPECT_NE(m.find("loading.strain_rate = -1"), std::string::npos) << m;
  EXPECT_NE(m.find("out of range"), std::string::npos) << m;
  EXPECT_NE(m.find("a number > 0 1/s"), std::string::npos) << m;
}

TEST(BadInput, ValueOutOfRange) {
  const auto m = error_of("[solid]\nporosity = 1.5\n");
  EXPECT_NE(m.find("solid.porosity = 1.5"), std::string::npos) << m;
  EXPECT_NE(m.find("(0, 1]"), std::string::npos) << m;
}

TEST(BadInput, UnknownChoice) {
  const auto m = error_of("[scene]\nplane = \"axisymmetric\"\n");
  EXPECT_NE(m.find("one of \"stress\", \"strain\""), std::string::npos) << m;
}

TEST(BadInput, PoissonRatioOutOfRange) {
  // E = 15 GPa with K = 2 GPa gives nu = (6 - 15)/12 < -1... and 9K < E: refused.
  const auto m = error_of("[solid]\nyoung_modulus = 15e9\nbulk_modulus = 1.5e9\n");
  EXPECT_NE(m.find("Poisson"), std::string::npos) << m;
  EXPECT_NE(m.find("nu in (-1, 0.5)"), std::string::npos) << m;
  EXPECT_NE(m.find("_scene.toml:3:"), std::string::npos) << m;
}

TEST(BadInput, TooCoarseSample) {
  const auto m = error_of("[sample]\nwidth = 0.01\nelement_size = 0.004\n");
  EXPECT_NE(m.find("sample.element_size = 0.004"), std::string::npos) << m;
  EXPECT_NE(m.find("W/d = 2.5"), std::string::npos) << m;
  EXPECT_NE(m.find("d <= W/4"), std::string::npos) << m;
}

TEST(BadInput, MissingFile) {
  try {
    read_scene_file("/nonexistent/scene.toml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/scene.toml: scene file not found"),
              std::string::npos)
        << e.what();
  }
}

TEST(BadInput, TomlSyntaxError) {
  const auto m = error_of("[solid]\nyoung_modulus = = 3\n");
  EXPECT_NE(m.find("scene.toml:2:"), std::string::npos) << m;
  EXPECT_NE(m.find("TOML syntax error"), std::string::npos) << m;
}

TEST(BadInput, OverrideMalformedAndTyped) {
  EXPECT_NE(error_of("", {"loading.strain_rate"}).find("key=value"), std::string::npos);
  const auto m = error_of("", {"loading.strain_rate=abc"});
  EXPECT_NE(m.find("--set loading.strain_rate=abc"), std::string::npos) << m;
  EXPECT_NE(m.find("expected a number"), std::string::npos) << m;
  EXPECT_NE(error_of("", {"solid.nope=1"}).find("unknown key"), std::string::npos);
}

TEST(Identity, RunIdStableUnderFormattingAndChangesWithPhysics) {
  const auto a = resolve_scene(read_scene_file(write("a.toml",
      "[solid]\nyoung_modulus = 15e9\nporosity = 0.1\n[loading]\nstrain_rate = 10\n")));
  const auto b = resolve_scene(read_scene_file(write("b.toml",
      "[loading]\nstrain_rate=10.0\n\n[solid]\nporosity   = 1e-1\nyoung_modulus = 15_000_000_000.0\n")));
  EXPECT_EQ(run_id(a), run_id(b));
  ParamSet p = read_scene_file(write("c.toml", "[loading]\nstrain_rate = 10\n[output]\nseries_every = 7\n"));
  EXPECT_EQ(run_id(resolve_scene(p)), run_id(a));  // output keys do not enter the id
  apply_override(p, "solid.porosity=0.11", "--set");
  EXPECT_NE(run_id(resolve_scene(p)), run_id(a));
}

TEST(BadInput, StressRuleFeedbackTooStrong) {
  // The guard uses the gain of the scene's closure, g = K_fl a^2 beta/(phi0 K) (model.md 11.13).
  // Plane strain (beta = 1): 2.2e9 * 0.65^2 / (0.05 * 12.5e9) = 1.49 >= 0.9: refused, "biot" suggested.
  const auto m = error_of("[scene]\nplane = \"strain\"\n[solid]\nporosity = 0.05\n[fluid]\nviscosity = 1e-3\n");
  EXPECT_NE(m.find("feedback gain"), std::string::npos) << m;
  EXPECT_NE(m.find("1.49"), std::string::npos) << m;
  EXPECT_NE(m.find("plane strain"), std::string::npos) << m;
  EXPECT_NE(m.find("\"biot\""), std::string::npos) << m;
  EXPECT_NE(m.find("solid.porosity"), std::string::npos) << m;
  EXPECT_EQ(error_of("[solid]\nporosity = 0.05\n[fluid]\npore_volume_rule = \"biot\"\n"), "");
  // Plane stress (the uniaxial default, beta = 0.378): phi0 = 0.05 gives g = 0.56, accepted (the
  // plane-strain gain used to refuse it; tests/engine/test_fluid.cpp runs it); phi0 = 0.02 gives
  // g = 1.40, still refused.
  EXPECT_EQ(error_of("[solid]\nporosity = 0.05\n[fluid]\nviscosity = 1e-3\n"), "");
  const auto ps = error_of("[solid]\nporosity = 0.02\n[fluid]\nviscosity = 1e-3\n");
  EXPECT_NE(ps.find("feedback gain"), std::string::npos) << ps;
  EXPECT_NE(ps.find("1.4"), std::string::npos) << ps;
  EXPECT_NE(ps.find("plane stress"), std::string::npos) << ps;
}

TEST(BadInput, StressModeNeedsItsTargetAndDuration) {
  EXPECT_NE(error_of("[loading]\nmode = \"stress\"\n").find("loading.target_stress"), std::string::npos);
  EXPECT_NE(error_of("[loading]\nmode = \"stress\"\ntarget_stress = 1e6\n").find("run.max_time"),
            std::string::npos);
}

TEST(BadInput, PeriodicSampleHasNoLateralFluidFaces) {
  const auto m = error_of("[sample]\nperiodic_x = true\n[fluid]\nboundary_left = \"drained\"\n");
  EXPECT_NE(m.find("fluid.boundary_left"), std::string::npos) << m;
  EXPECT_NE(m.find("periodic"), std::string::npos) << m;
}
