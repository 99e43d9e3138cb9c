// The scene kinds' table (engine/protocol.hpp): each kind's vocabulary is declared once and read
// through the table: its keys refused in other kinds, its statuses with their class, its default
// plane and surface conditions, and the derived values a report reads for a stored run equal what
// the run itself used.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "engine/protocol.hpp"
#include "engine/simulation.hpp"
#include "tests/engine/scene_helpers.hpp"

namespace hca {
namespace {

std::string error_of(std::initializer_list<std::string> sets) {
  try {
    test::scene_of(sets);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Vocabulary, EveryStatusHasOneClassAndTheRunLoopsAreThere) {
  std::set<std::string> names;
  for (const StatusSpec& s : run_statuses()) EXPECT_TRUE(names.insert(s.name).second) << s.name;
  EXPECT_EQ(status_class("ok"), StatusClass::finished);
  for (const char* s : {"max_strain", "max_time", "max_steps"}) EXPECT_EQ(status_class(s), StatusClass::not_fitted) << s;
  for (const char* s : {"timeout", "unstable", "error", "fluid_unconverged"})
    EXPECT_EQ(status_class(s), StatusClass::failed) << s;
  EXPECT_EQ(status_class("pending"), std::nullopt);  // a store's state, not a run's end
  EXPECT_EQ(status_class("running"), std::nullopt);
  // a kind's own statuses come from its row of the table, with their class
  std::size_t own = 0, own_failed = 0, own_not_fitted = 0;
  for (const ProtocolSpec& p : protocol_table())
    for (const StatusSpec& s : p.statuses) {
      EXPECT_EQ(status_class(s.name), s.cls) << s.name;
      EXPECT_NE(s.cls, StatusClass::finished) << s.name << ": only the run loop's ok is a result";
      ++own;
      own_failed += s.cls == StatusClass::failed;
      own_not_fitted += s.cls == StatusClass::not_fitted;
    }
  EXPECT_EQ(run_statuses().size(), 8 + own);
  EXPECT_EQ(statuses_of(StatusClass::failed).size(), 4 + own_failed);
  EXPECT_EQ(statuses_of(StatusClass::not_fitted).size(), 3 + own_not_fitted);
  // the shear kind's: a failure in stage 1, and a drop without band fracture (not fitted)
  EXPECT_EQ(status_class("stage1_failure"), StatusClass::failed);
  EXPECT_EQ(status_class("drop_without_band"), StatusClass::not_fitted);
}

TEST(Vocabulary, AKindsKeysAreRefusedInAnotherKindNamingTheOwner) {
  std::set<std::string> kinds;
  for (const ProtocolSpec& p : protocol_table()) kinds.insert(p.kind);
  std::size_t owned = 0;
  for (const ParamSpec& s : param_specs()) {
    if (s.kind.empty()) continue;
    ++owned;
    EXPECT_TRUE(kinds.count(s.kind)) << s.key << " owned by an unknown kind " << s.kind;
  }
  EXPECT_GT(owned, 20u);  // loading.mode ... and the interface.* table
  const std::string e = error_of({"loading.normal_stress=1e6"});  // the default kind is the table's first
  EXPECT_NE(e.find("loading.normal_stress"), std::string::npos) << e;
  EXPECT_NE(e.find("belongs to the shear scene"), std::string::npos) << e;
  const std::string f = error_of({"scene.kind=shear", "loading.platen=bonded"});
  EXPECT_NE(f.find("belongs to the uniaxial scene"), std::string::npos) << f;
}

TEST(Vocabulary, DefaultPlaneAndSurfaceConditionsAreTheKinds) {
  EXPECT_EQ(test::scene_of({}).plane, protocol_table().front().default_plane);
  EXPECT_EQ(test::scene_of({"scene.kind=shear"}).plane, Plane::strain);
  ParamSet wet;
  wet.mark_table("fluid");
  wet.set("fluid.boundary_top", std::string("held"), SourceLoc{"t.toml", 3, 1});
  try {
    resolve_scene(wet);
    ADD_FAILURE() << "a held surface accepted in a uniaxial scene";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not a surface condition of the uniaxial scene"), std::string::npos)
        << e.what();
  }
  wet.set("scene.kind", std::string("shear"), SourceLoc{"t.toml", 1, 1});
  EXPECT_EQ(resolve_scene(wet).fluid->top, FluidFace::held);
}

TEST(Vocabulary, DerivedValuesOfTheRecordAreWhatTheRunUsed) {
  // the shear layer at 48 row spacings (the tests' resolution), wet: the report's derived values
  // from the resolved record alone equal the run's own (its lattice, its derived numerics)
  const Scene s = test::scene_of(
      {"scene.kind=shear", "sample.element_size=0.0002406", "solid.permeability=1e-15", "fluid.viscosity=1e-3"});
  const Simulation sim(s);
  const nlohmann::json d = derived_values(s.resolved), run = sim.derived();
  EXPECT_EQ(d.at("rows").get<int>(), sim.lattice().rows);
  for (const char* k : {"rows", "interface_first_row", "interface_rows", "interface_width_fraction"})
    EXPECT_EQ(d.at(k), run.at(k)) << k;
  EXPECT_EQ(d.at("fluid_feedback_gain").get<double>(), s.fluid->feedback_gain);  // bitwise: one function
  EXPECT_EQ(d.at("solid_biot_a").get<double>(), s.solid.biot_a);
  int layer = 0;
  for (std::size_t i = 0; i < sim.elements().size(); ++i) layer += sim.elements().material[i] == 1;
  EXPECT_EQ(layer, d.at("interface_rows").get<int>() * sim.lattice().per_row);
}

}  // namespace
}  // namespace hca
