// Element-steps per second of the engine on one core: a dry elastic-brittle sample, the same with
// plasticity on, the wet sample without and with filtration (explicit; implicit at the drained
// end, with both preconditioners), at about 1e3, 1e4 and 1e5 elements
// (uniaxial compression, plane stress except the plastic case, plane strain).
//   ./build/bench/engine_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <string>

#include "engine/params.hpp"
#include "engine/scene.hpp"
#include "engine/simulation.hpp"

namespace {

enum class Model { brittle, plastic, undrained, coupled, drained_implicit };

hca::Scene scene(int per_row, Model model) {
  const bool plastic = model == Model::plastic;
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
  if (model == Model::undrained || model == Model::coupled || model == Model::drained_implicit) {
    p.mark_table("fluid");
    set(model == Model::undrained ? "solid.permeability=0"
        : model == Model::coupled ? "solid.permeability=1e-15"
                                  : "solid.permeability=2e-12");  // A = 3e4 Pa at W = 10 mm
    if (model == Model::drained_implicit) set("fluid.filtration=implicit");
  }
  return hca::resolve_scene(p);
}

void run(benchmark::State& state, Model model, hca::SimOptions options = {}) {
  hca::Simulation sim(scene(int(state.range(0)), model), options);
  for (int k = 0; k < 200; ++k) sim.step();  // leave the start-up
  for (auto _ : state) sim.step();
  const auto n = double(sim.elements().size());
  state.counters["elements"] = n;
  state.counters["element_steps_per_s"] =
      benchmark::Counter(n * double(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_DryElasticBrittle(benchmark::State& s) { run(s, Model::brittle); }
void BM_DryPlastic(benchmark::State& s) { run(s, Model::plastic); }
// pore fluid coupled to the stresses, no transfer stage (k = 0)
void BM_WetUndrained(benchmark::State& s) { run(s, Model::undrained); }
// fully coupled: k = 1e-15 m^2 (A_fluid = 6e7 Pa at W = 10 mm), explicit filtration, 1 sub-step
void BM_WetCoupled(benchmark::State& s) { run(s, Model::coupled); }
// the drained end (A_fluid = 3e4 Pa): backward-Euler filtration, CG preconditioned by the kept
// Cholesky factorization, and (for comparison, in the same binary) by Jacobi
void BM_DrainedImplicit(benchmark::State& s) { run(s, Model::drained_implicit); }
void BM_DrainedImplicitJacobi(benchmark::State& s) {
  hca::SimOptions o;
  o.reuse_factorization = false;
  run(s, Model::drained_implicit, o);
}

}  // namespace

// per_row 21, 66, 208 -> about 1.0e3, 1.0e4, 1.0e5 elements (H = 2W)
BENCHMARK(BM_DryElasticBrittle)->Arg(21)->Arg(66)->Arg(208)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DryPlastic)->Arg(21)->Arg(66)->Arg(208)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_WetUndrained)->Arg(21)->Arg(66)->Arg(208)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_WetCoupled)->Arg(21)->Arg(66)->Arg(208)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DrainedImplicit)->Arg(21)->Arg(66)->Arg(208)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DrainedImplicitJacobi)->Arg(21)->Arg(66)->Arg(208)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
