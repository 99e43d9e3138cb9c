#pragma once
// The design of a study: the fully expanded list of points (Cartesian product of the factors'
// levels, derived settings applied, every scene resolved) with their run ids. Expanding never
// runs anything and writes nothing; every problem is an InputError before any run.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/scene.hpp"
#include "sweep/study.hpp"

namespace hca::sweep {

struct Point {
  std::size_t index = 0;    // position in the expanded order (first factor outermost)
  nlohmann::json values;    // swept column -> value (factor keys, variables, derived keys)
  Scene scene;              // resolved
  std::string run_id;       // engine run id (physics identity)
};

struct Design {
  std::vector<std::string> columns;  // swept columns, in study order
  std::vector<Point> points;
  std::string hash;                  // sha256 of the canonical point list (columns, values, run ids)
  // Distinct runs in order of their first point (points with equal physics share one run).
  std::vector<std::size_t> run_points;  // index of the first point of each distinct run
  // What the user should know before the runs (once each): e.g. a fluid-only key on a dry base,
  // which has no effect on any point.
  std::vector<std::string> warnings;
};

// The most points a design may hold. An expanded point (its resolved scene included) costs about
// 7 KB, so a design stays under about 0.7 GB; larger studies are split (docs/sweep.md).
inline constexpr std::size_t kMaxPoints = 100'000;

Design expand(const Study& study);

nlohmann::json to_json(const ParamValue& v);

}  // namespace hca::sweep
