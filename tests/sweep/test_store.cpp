// The SQLite store: schema version, design, recording, the results view's columns, resume
// statuses, integrity.
#include <gtest/gtest.h>

#include "study_helpers.hpp"
#include "sweep/executor.hpp"
#include "sweep/store.hpp"

using namespace hca::sweep;
using hca::sweep::test::temp_dir;
using hca::sweep::test::write_study;

TEST(Store, DesignRecordAndView) {
  const Study st = read_study(write_study("store", R"X(
[[factor]]
kind = "grid"
key = "loading.strain_rate"
values = [80, 100]
)X"));
  const Design d = expand(st);
  const std::string db = (temp_dir("store-db") / "s.sqlite").string();
  {
    Store s(db, Store::Mode::write);
    EXPECT_THROW(Store(db, Store::Mode::write), std::runtime_error);  // one writer
    s.write_design(st, d);
    for (const auto& [id, status] : s.run_statuses()) EXPECT_EQ(status, "pending");
    const int session = s.begin_session({{"test", true}});
    s.mark_running({d.points[0].run_id}, session);
    TaskResult r = execute(st, d.points[0], Task{0, d.points[0].run_id, 1, {}}, std::filesystem::path(db).parent_path(), "test");
    ASSERT_EQ(r.status, "ok") << r.message;
    s.record(r, session, true);
    TaskResult bad;
    bad.task = Task{1, d.points[1].run_id, 1, {}};
    bad.status = "unstable";
    bad.message = "non-finite";
    bad.outcomes = {{"strength_Pa", 1.0}};
    s.record(bad, session, true);
    s.rebuild_view();
    EXPECT_EQ(s.integrity_check(), "ok");
  }
  Store s(db, Store::Mode::read);
  Stmt v(s.db(), "PRAGMA user_version");
  ASSERT_TRUE(v.step());
  EXPECT_EQ(v.integer(0), kSchemaVersion);
  Stmt q(s.db(), "SELECT \"loading.strain_rate\", status, strength_Pa FROM results ORDER BY point");
  ASSERT_TRUE(q.step());
  EXPECT_EQ(q.real(0), 80);
  EXPECT_EQ(q.text(1), "ok");
  EXPECT_GT(q.real(2), 1e6);
  ASSERT_TRUE(q.step());
  EXPECT_EQ(q.text(1), "unstable");
  EXPECT_TRUE(q.is_null(2));  // a failed run's outcomes never appear as results
  Stmt n(s.db(), "SELECT COUNT(DISTINCT name), COUNT(*) FROM series");
  ASSERT_TRUE(n.step());
  EXPECT_GT(n.integer(0), 3);
  EXPECT_GT(n.integer(1), 10);
}
