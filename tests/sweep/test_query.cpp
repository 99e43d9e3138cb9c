// The query API of a store (sweep/query.hpp): the results view as cells, the runs with their
// scenes and kinds, counts, totals, failures, scene-key extremes, profiles, outcomes and series.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "study_helpers.hpp"
#include "sweep/executor.hpp"
#include "sweep/query.hpp"

using namespace hca::sweep;
using hca::sweep::test::temp_dir;
using hca::sweep::test::write_study;

namespace {

// A store of three points: an ok run (with a hand-made profile), an unstable one and a pending one.
struct QueryStore {
  std::string db;
  Design d;
  QueryStore() {
    const Study st = read_study(write_study("query", R"X(
[[factor]]
kind = "grid"
key = "loading.strain_rate"
values = [80, 100, 120]
)X"));
    d = expand(st);
    db = (temp_dir("query-db") / "q.sqlite").string();
    Store s(db, Store::Mode::write);
    s.write_design(st, d);
    const int session = s.begin_session({{"test", true}});
    TaskResult r =
        execute(st, d.points[0], Task{0, d.points[0].run_id, 1, {}}, std::filesystem::path(db).parent_path(), "test");
    EXPECT_EQ(r.status, "ok") << r.message;
    r.profiles.clear();
    hca::ProbeProfile p;
    p.label = "strain_0.001";
    p.strain = 1e-3;
    p.stress = 2e6;
    p.x = {0.0, 1.0, 2.0};
    p.pressure = {1.0, NAN, 3.0};  // NaN is stored as NULL and reads 0
    p.mean = {-1.0, -2.0, -3.0};
    r.profiles.push_back(p);
    p.label = "peak";
    p.x = {5.0};
    p.pressure = {6.0};
    p.mean = {7.0};
    r.profiles.push_back(p);
    s.record(r, session, true);
    TaskResult bad;
    bad.task = Task{1, d.points[1].run_id, 1, {}};
    bad.status = "unstable";
    bad.message = "non-finite";
    s.record(bad, session, true);
    s.end_session(session);
    s.rebuild_view();
  }
};

}  // namespace

TEST(Query, ResultsViewAndRuns) {
  const QueryStore q;
  const Store s(q.db, Store::Mode::read);
  const ResultsView all = results_view(s);
  ASSERT_GE(all.columns.size(), 5u);
  EXPECT_EQ(all.columns[0], "point");
  EXPECT_EQ(all.columns[1], "run_id");
  EXPECT_EQ(all.columns[2], "status");
  EXPECT_EQ(all.columns[3], "loading.strain_rate");
  ASSERT_GE(all.columns.size(), 2u);
  EXPECT_EQ(all.columns[all.columns.size() - 2], "message");
  EXPECT_EQ(all.columns.back(), "status_class");
  ASSERT_EQ(all.rows.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(all.rows[i][0].integer(), std::int64_t(i));
  EXPECT_EQ(all.rows[0][2].text(), "ok");
  EXPECT_EQ(all.rows[1][2].text(), "unstable");
  EXPECT_EQ(all.rows[2][2].text(), "pending");
  const std::size_t message = all.columns.size() - 2;
  EXPECT_EQ(all.rows[1][message].text(), "non-finite");
  EXPECT_TRUE(all.rows[2][message].is_null());  // a pending run has no message
  EXPECT_TRUE(all.rows[2].back().is_null());    // nor a status class
  EXPECT_EQ(all.rows[2][3].number(), 120);
  const auto strength = std::find(all.columns.begin(), all.columns.end(), "strength_Pa") - all.columns.begin();
  ASSERT_LT(std::size_t(strength), all.columns.size());
  EXPECT_TRUE(all.rows[0][strength].is_number());
  EXPECT_GT(all.rows[0][strength].number(), 1e6);
  EXPECT_TRUE(all.rows[1][strength].is_null());  // a failed run has no outcomes in the view
  EXPECT_TRUE(std::isnan(all.rows[1][strength].number()));
  EXPECT_TRUE(all.rows[0][1].is_text());
  EXPECT_TRUE(std::isnan(all.rows[0][1].number()));
  EXPECT_EQ(all.rows[0][strength].text(), "");

  const ResultsView ok = results_view(s, RunSelection::ok);
  EXPECT_EQ(ok.columns, all.columns);
  ASSERT_EQ(ok.rows.size(), 1u);
  EXPECT_EQ(ok.rows[0][1].text(), q.d.points[0].run_id);

  const auto runs = study_runs(s);
  ASSERT_EQ(runs.size(), 3u);
  EXPECT_EQ(runs[1].point, 1);
  EXPECT_EQ(runs[1].status, "unstable");
  EXPECT_EQ(runs[1].message, "non-finite");
  EXPECT_EQ(runs[2].message, "");
  for (const StoredRun& r : runs) {
    EXPECT_EQ(r.kind, "uniaxial");
    ASSERT_TRUE(r.scene.is_object());
    EXPECT_EQ(r.scene.at("scene.kind"), "uniaxial");
  }
  EXPECT_EQ(runs[2].scene.at("loading.strain_rate").get<double>(), 120);
  const auto ok_runs = study_runs(s, RunSelection::ok);
  ASSERT_EQ(ok_runs.size(), 1u);
  EXPECT_EQ(ok_runs[0].run_id, q.d.points[0].run_id);
}

TEST(Query, CountsTotalsAndFailures) {
  const QueryStore q;
  const Store s(q.db, Store::Mode::read);
  const auto by = status_counts(s);
  EXPECT_EQ(by, (std::map<std::string, std::int64_t>{{"ok", 1}, {"pending", 1}, {"unstable", 1}}));
  const RunTotals t = ok_run_totals(s);
  EXPECT_GE(t.wall_s_sum, 0);
  EXPECT_GE(t.span_s, 0);
  EXPECT_TRUE(t.model_version.has_value());
  EXPECT_TRUE(t.code_version.has_value());
  EXPECT_EQ(session_count(s), 1);
  const auto f = failure_groups(s);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].status, "unstable");
  EXPECT_EQ(f[0].message, "non-finite");
  EXPECT_EQ(f[0].count, 1);
  EXPECT_EQ(f[0].first_point, 1);
  EXPECT_EQ(f[0].last_point, 1);
}

TEST(Query, SceneKeyExtremes) {
  const QueryStore q;
  const Store s(q.db, Store::Mode::read);
  const auto rate = scene_key_extremes(s, "loading.strain_rate");  // the ok run only
  EXPECT_EQ(rate.min, 80.0);
  EXPECT_EQ(rate.max, 80.0);
  EXPECT_EQ(scene_key_extremes(s, "loading.strain_rate", std::nullopt, "uniaxial").max, 80.0);
  const auto other = scene_key_extremes(s, "loading.strain_rate", std::nullopt, "shear");
  EXPECT_FALSE(other.min.has_value());
  EXPECT_FALSE(other.max.has_value());
  const auto missing = scene_key_extremes(s, "no.such_key");
  EXPECT_FALSE(missing.max.has_value());
  EXPECT_EQ(scene_key_extremes(s, "no.such_key", -1.5).max, -1.5);
}

TEST(Query, ProfilesOutcomesSeries) {
  const QueryStore q;
  const Store s(q.db, Store::Mode::read);
  const std::string id = q.d.points[0].run_id;
  const auto p = run_profiles(s, id);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0].label, "peak");  // by label
  EXPECT_EQ(p[0].position, std::vector<double>{5.0});
  EXPECT_EQ(p[1].label, "strain_0.001");
  EXPECT_EQ(p[1].strain, 1e-3);
  EXPECT_EQ(p[1].stress, 2e6);
  EXPECT_EQ(p[1].coordinate, "x_m");
  EXPECT_EQ(p[1].position, (std::vector<double>{0.0, 1.0, 2.0}));
  EXPECT_EQ(p[1].pore_pressure, (std::vector<double>{1.0, 0.0, 3.0}));
  EXPECT_EQ(p[1].sigma_mean, (std::vector<double>{-1.0, -2.0, -3.0}));
  EXPECT_TRUE(run_profiles(s, q.d.points[1].run_id).empty());

  EXPECT_EQ(run_at_point(s, 1), q.d.points[1].run_id);
  EXPECT_FALSE(run_at_point(s, 99).has_value());

  const auto o = run_outcomes(s, id);
  ASSERT_TRUE(o.count("strength_Pa"));
  EXPECT_GT(o.at("strength_Pa"), 1e6);
  EXPECT_TRUE(run_outcomes(s, q.d.points[1].run_id).empty());

  const auto series = run_series(s, id);
  ASSERT_TRUE(series.count("axial_stress_Pa"));
  ASSERT_TRUE(series.count("axial_strain"));
  EXPECT_GT(series.at("axial_stress_Pa").size(), 10u);
  EXPECT_EQ(series.at("axial_stress_Pa").size(), series.at("axial_strain").size());
  EXPECT_TRUE(run_series(s, "no-such-run").empty());
}
