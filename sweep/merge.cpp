// `hca merge`: union of shard databases of one study. Per run the best record wins
// (finished > failed > running > pending); equal ranks keep what `out` already has.
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <stdexcept>

#include "sweep/store.hpp"

namespace hca::sweep {

void merge_stores(const std::string& out, const std::vector<std::string>& inputs) {
  for (const auto& in : inputs) {
    if (!std::filesystem::exists(in)) throw std::runtime_error("merge: " + in + " does not exist");
    if (std::filesystem::exists(out) && std::filesystem::equivalent(in, out))
      throw std::runtime_error("merge: input " + in + " is the output");
  }
  { Store check_inputs_readable(inputs.front(), Store::Mode::read); }
  Store dst(out, Store::Mode::write);
  const std::string rank =
      "CASE {0}.status WHEN 'ok' THEN 3 WHEN 'max_strain' THEN 3 WHEN 'max_steps' THEN 3 WHEN 'max_time' THEN 3 "
      "WHEN 'timeout' THEN 2 WHEN 'unstable' THEN 2 WHEN 'error' THEN 2 WHEN 'running' THEN 1 ELSE 0 END";
  for (const auto& in : inputs) {
    { Store src_check(in, Store::Mode::read); }  // schema version check
    Stmt att(dst.db(), "ATTACH DATABASE ?1 AS src");
    att.bind(1, in);
    att.run();
    try {
      std::string src_hash, src_name;
      {
        Stmt s(dst.db(), "SELECT design_hash, name FROM src.study WHERE id = 1");
        if (!s.step()) throw std::runtime_error("merge: " + in + " holds no study");
        src_hash = s.text(0);
        src_name = s.text(1);
      }
      const auto mine = dst.study();
      // Designs of one study that grew: the one whose runs include all of the other's wins (the
      // grown design); designs where neither holds the other are of different studies.
      bool adopt_src = !mine;
      if (mine && mine->design_hash != src_hash) {
        auto ids = [&](const char* schema) {
          std::set<std::string> r;
          Stmt q(dst.db(), fmt::format("SELECT DISTINCT run_id FROM {}.points", schema));
          while (q.step()) r.insert(q.text(0));
          return r;
        };
        const auto a = ids("main"), b = ids("src");
        const bool src_grew = std::includes(b.begin(), b.end(), a.begin(), a.end());
        const bool dst_grew = std::includes(a.begin(), a.end(), b.begin(), b.end());
        if (!src_grew && !dst_grew)
          throw std::runtime_error(fmt::format(
              "merge: {} holds a different design of study '{}' (design hash {} vs {} in {}), and neither "
              "holds all runs of the other; merge only shards of one study file (a study that grew is fine)",
              in, src_name, src_hash.substr(0, 12), mine->design_hash.substr(0, 12), out));
        adopt_src = src_grew;
      }
      dst.transaction([&] {
        if (adopt_src) {
          dst.exec("DELETE FROM main.study");
          dst.exec("DELETE FROM main.points");
          dst.exec("INSERT INTO main.study SELECT * FROM src.study");
          dst.exec("INSERT INTO main.points SELECT * FROM src.points");
        }
        dst.exec(fmt::format(
            "CREATE TEMP TABLE better AS SELECT s.run_id FROM src.runs s LEFT JOIN main.runs m "
            "ON m.run_id = s.run_id WHERE m.run_id IS NULL OR ({}) > ({})",
            fmt::format(fmt::runtime(rank), "s"), fmt::format(fmt::runtime(rank), "m")));
        for (const char* t : {"outcomes", "series", "runs"})
          dst.exec(fmt::format("DELETE FROM main.{} WHERE run_id IN (SELECT run_id FROM temp.better)", t));
        for (const char* t : {"runs", "outcomes", "series"})
          dst.exec(fmt::format(
              "INSERT INTO main.{0} SELECT * FROM src.{0} WHERE run_id IN (SELECT run_id FROM temp.better)", t));
        dst.exec("DROP TABLE temp.better");
      });
    } catch (...) {
      dst.exec("DETACH DATABASE src");
      throw;
    }
    dst.exec("DETACH DATABASE src");
  }
  const int session = dst.begin_session({{"command", "merge"}, {"inputs", inputs}});
  dst.end_session(session);
  dst.rebuild_view();
}

}  // namespace hca::sweep
