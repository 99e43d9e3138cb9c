// The store's `fits` table (schema version 2): add, list, and reading a version-1 store.
#include <gtest/gtest.h>

#include "study_helpers.hpp"
#include "sweep/fits.hpp"
#include "sweep/store.hpp"

using namespace hca::sweep;
using hca::sweep::test::temp_dir;
using hca::sweep::test::write_study;

TEST(StoreFits, AddAndList) {
  const Study st = read_study(write_study("fits", R"X(
[[factor]]
kind = "grid"
key = "loading.strain_rate"
values = [80, 100]
)X"));
  const Design d = expand(st);
  const std::string db = (temp_dir("fits-db") / "s.sqlite").string();
  {
    Store s(db, Store::Mode::write);
    s.write_design(st, d);
    FitRecord r;
    r.law = "logistic";
    r.x_column = "a_fluid_Pa";
    r.y_column = "strength_Pa";
    r.selection = {{"statuses_used", {"ok"}}};
    r.parameters = {{"p", {{"value", 1.8}, {"stderr", 0.1}}}};
    r.quality = {{"r2", 0.99}, {"n_points", 33}};
    r.n_points = 33;
    r.json_file = "fit-logistic.json";
    r.result = {{"law", "logistic"}};
    EXPECT_EQ(add_fit(s, r), 1);
    r.law = "shear";
    r.constrained = false;
    r.warnings = {"flat"};
    EXPECT_EQ(add_fit(s, r), 2);
  }
  Store s(db, Store::Mode::read);
  const auto fits = list_fits(s);
  ASSERT_EQ(fits.size(), 2u);
  EXPECT_EQ(fits[0].law, "logistic");
  EXPECT_EQ(fits[0].design_hash, d.hash);  // filled from the study row
  EXPECT_FALSE(fits[0].created_at.empty());
  EXPECT_DOUBLE_EQ(fits[0].parameters["p"]["value"].get<double>(), 1.8);
  EXPECT_EQ(fits[0].n_points, 33);
  EXPECT_TRUE(fits[0].constrained);
  EXPECT_EQ(fits[1].law, "shear");
  EXPECT_FALSE(fits[1].constrained);
  EXPECT_EQ(fits[1].warnings.size(), 1u);
  EXPECT_THROW(add_fit(s, fits[0]), std::runtime_error);  // read-only connection
}

TEST(StoreFits, VersionOneStoreIsReadAndMigrated) {
  const std::string db = (temp_dir("fits-v1") / "s.sqlite").string();
  {
    Store s(db, Store::Mode::write);
    // as written by an hca before the fits table: without what versions 2, 3 and 4 added
    s.exec("DROP TABLE fits");
    s.exec("DROP TABLE profiles");
    s.exec("ALTER TABLE runs DROP COLUMN status_class");
    s.exec("ALTER TABLE runs DROP COLUMN derived");
    s.exec("PRAGMA user_version = 1");
  }
  {
    Store r(db, Store::Mode::read);  // readers accept version 1
    EXPECT_TRUE(list_fits(r).empty());
  }
  Store w(db, Store::Mode::write);  // a writer migrates it
  Stmt v(w.db(), "PRAGMA user_version");
  ASSERT_TRUE(v.step());
  EXPECT_EQ(v.integer(0), kSchemaVersion);
  FitRecord r;
  r.law = "logistic";
  EXPECT_EQ(add_fit(w, r), 1);
}
