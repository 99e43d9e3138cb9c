// run_id is stable under key order, whitespace, comments and number formatting, and changes when
// a physics value changes (exact string comparison of the ids).
#include <gtest/gtest.h>

#include "study_helpers.hpp"
#include "sweep/design.hpp"

using namespace hca::sweep;
using hca::sweep::test::write_study;

namespace {
std::vector<std::string> ids(const std::string& name, const std::string& text) {
  std::vector<std::string> out;
  for (const auto& p : expand(read_study(write_study(name, text, false))).points) out.push_back(p.run_id);
  return out;
}
}  // namespace

TEST(RunId, StableUnderFormatting) {
  const auto a = ids("fmt-a", R"X(
[base.sample]
width = 0.01
element_size = 0.001
[base.loading]
strain_rate = 100.0
[base.solid]
young_modulus = 15e9
bulk_modulus = 12.5e9
[[factor]]
kind = "grid"
key = "solid.porosity"
values = [0.1, 0.2]
)X");
  const auto b = ids("fmt-b", R"X(# same physics, other spelling
[base.solid]
bulk_modulus   =   1.25e10     # reordered, other formatting
young_modulus = 15_000_000_000.0
[base.loading]
strain_rate = 1e2
[base.sample]
element_size = 1.0e-3
width = 0.010
[[factor]]
kind = "points"
keys = ["solid.porosity"]
values = [[1e-1], [0.20]]
)X");
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a, b);
  EXPECT_EQ(a[0].size(), 16u);
}

TEST(RunId, ChangesWithPhysicsNotWithOutputKeys) {
  const std::string base = "[base.sample]\nwidth = 0.01\nelement_size = 0.001\n";
  const auto a = ids("phys-a", base);
  EXPECT_NE(a, ids("phys-b", base + "[base.solid]\ncompressive_strength = 71e6\n"));
  EXPECT_NE(a, ids("phys-c", base + "[base.scene]\nseed = 2\n"));
  // Defaults written out explicitly are the same physics.
  EXPECT_EQ(a, ids("phys-d", base + "[base.solid]\ncompressive_strength = 70e6\n"));
  // Output keys do not enter the identity.
  EXPECT_EQ(a, ids("phys-e", base + "[base.output]\nmax_wall_s = 5\nseries_every = 10\n"));
}

TEST(RunId, BaseFileWithOverridesEqualsInlineBase) {
  const std::string file = std::string("[base]\nfile = \"") + HCA_SWEEP_TEST_DATA + "/tiny-scene.toml\"\n";
  const auto a = ids("ov-a", file + "[base.loading]\nstrain_rate = 50\n");
  const auto b = ids("ov-b", R"X(
[base.sample]
width = 0.01
element_size = 0.001
[base.solid]
strength_scatter = 0.1
[base.loading]
strain_rate = 50
)X");
  EXPECT_EQ(a, b);
}
