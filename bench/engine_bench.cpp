// Element-steps per second of the engine on one core: a dry elastic-brittle sample, the same with
// plasticity on, the wet sample without and with filtration (explicit; implicit at the drained
// end, with both preconditioners), at about 1e3, 1e4 and 1e5 elements
// (uniaxial compression, plane stress except the plastic case, plane strain); and the constrained
// shear sample of Figs. 4-7 (L = 10 mm at 48, 96 and 192 row spacings, 50 1/s) at the undrained
// end A' = 2e5 MPa and at A' = 2 MPa, where explicit filtration takes 36 sub-steps a step.
//   ./build/bench/engine_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <string>

#include <fmt/format.h>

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

// The shear scene (scenes/shear-undrained.toml) at `spacings` row spacings across L = 10 mm and
// A' = eta eps_dot L^2 / (4 k) (Pa).
hca::Scene shear_scene(int spacings, double a_shear_Pa) {
  hca::ParamSet p;
  auto set = [&](const std::string& s) { hca::apply_override(p, s, "bench"); };
  p.mark_table("fluid");
  const double L = 0.01, rate = 50, eta = 1e-3;
  set("scene.kind=shear");
  set("sample.height=" + std::to_string(L));
  set(fmt::format("sample.element_size={:.17g}", L / (spacings * 0.8660254037844386)));
  set(fmt::format("solid.permeability={:.17g}", eta * rate * L * L / (4 * a_shear_Pa)));
  set("fluid.viscosity=1e-3");
  set("loading.normal_stress=41.7e6");
  set("loading.strain_rate=50");
  return hca::resolve_scene(p);
}

void run_scene(benchmark::State& state, const hca::Scene& scene, hca::SimOptions options = {}) {
  hca::Simulation sim(scene, options);
  for (int k = 0; k < 200; ++k) sim.step();  // leave the start-up
  for (auto _ : state) sim.step();
  const auto n = double(sim.elements().size());
  state.counters["elements"] = n;
  state.counters["element_steps_per_s"] =
      benchmark::Counter(n * double(state.iterations()), benchmark::Counter::kIsRate);
}

void run(benchmark::State& state, Model model, hca::SimOptions options = {}) {
  run_scene(state, scene(int(state.range(0)), model), options);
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

void BM_ShearUndrainedEnd(benchmark::State& s) { run_scene(s, shear_scene(int(s.range(0)), 2e11)); }
void BM_ShearA2MPa(benchmark::State& s) { run_scene(s, shear_scene(int(s.range(0)), 2e6)); }

}  // namespace

// per_row 21, 66, 208 -> about 1.0e3, 1.0e4, 1.0e5 elements (H = 2W)
BENCHMARK(BM_DryElasticBrittle)->Arg(21)->Arg(66)->Arg(208)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DryPlastic)->Arg(21)->Arg(66)->Arg(208)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_WetUndrained)->Arg(21)->Arg(66)->Arg(208)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_WetCoupled)->Arg(21)->Arg(66)->Arg(208)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DrainedImplicit)->Arg(21)->Arg(66)->Arg(208)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DrainedImplicitJacobi)->Arg(21)->Arg(66)->Arg(208)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ShearUndrainedEnd)->Arg(48)->Arg(96)->Arg(192)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ShearA2MPa)->Arg(48)->Arg(96)->Arg(192)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
