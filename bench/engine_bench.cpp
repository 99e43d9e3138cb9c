// Element-steps per second of the engine on one core: a dry elastic-brittle sample and the same
// with plasticity on, at about 1e3, 1e4 and 1e5 elements (uniaxial compression, plane stress for
// the brittle case, plane strain for the plastic one).
//   ./build/bench/engine_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <string>

#include "engine/params.hpp"
#include "engine/scene.hpp"
#include "engine/simulation.hpp"

namespace {

hca::Scene scene(int per_row, bool plastic) {
  hca::ParamSet p;
  const double d = 0.00025;
  auto set = [&](const std::string& s) { hca::apply_override(p, s, "bench"); };
  set("sample.width=" + std::to_string(per_row * d));
  set("sample.element_size=" + std::to_string(d));
  set("loading.strain_rate=25");
  if (plastic) {
    set("scene.plane=strain");
    set("solid.plasticity=true");
  }
  return hca::resolve_scene(p);
}

void run(benchmark::State& state, bool plastic) {
  hca::Simulation sim(scene(int(state.range(0)), plastic));
  for (int k = 0; k < 200; ++k) sim.step();  // leave the start-up
  for (auto _ : state) sim.step();
  const auto n = double(sim.elements().size());
  state.counters["elements"] = n;
  state.counters["element_steps_per_s"] =
      benchmark::Counter(n * double(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_DryElasticBrittle(benchmark::State& s) { run(s, false); }
void BM_DryPlastic(benchmark::State& s) { run(s, true); }

}  // namespace

// per_row 21, 66, 208 -> about 1.0e3, 1.0e4, 1.0e5 elements (H = 2W)
BENCHMARK(BM_DryElasticBrittle)->Arg(21)->Arg(66)->Arg(208)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DryPlastic)->Arg(21)->Arg(66)->Arg(208)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
