// fit_bench: wall time of one logistic (eq. 13) fit of 100 points, the whole pipeline of fit_law
// (DIRECT-L global stage, 8 GSL polishes, covariance, quality). Median is recorded in docs/fit.md.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "fit/fit_law.hpp"
#include "fit/laws.hpp"

namespace {

hca::fit::Table data_100() {
    std::mt19937_64 rng(42);
    hca::fit::Table t;
    t.columns = {"a_fluid_Pa", "strength_Pa"};
    const double th[] = {62.8e6, 70e6, 1.5e6, 1.8};
    for (int i = 0; i < 100; ++i) {
        const double x = std::pow(10.0, 4.0 + 5.0 * i / 99.0);
        const double u1 = (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53;
        const double u2 = (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53;
        const double g = std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
        t.rows.push_back({x, hca::fit::Logistic::eval(x, th) + 0.1e6 * g});
    }
    return t;
}

void BM_LogisticFit100(benchmark::State& state) {
    const hca::fit::Table t = data_100();
    for (auto _ : state) {
        hca::fit::FitResult r = hca::fit::fit_law("logistic", t);
        benchmark::DoNotOptimize(r.quality.chi2);
    }
}
BENCHMARK(BM_LogisticFit100)->Unit(benchmark::kMillisecond)->Repetitions(10)->ReportAggregatesOnly(true);

void BM_LogisticFit100Bootstrap100(benchmark::State& state) {
    const hca::fit::Table t = data_100();
    hca::fit::FitOptions o;
    o.bootstrap = 100;
    for (auto _ : state) {
        hca::fit::FitResult r = hca::fit::fit_law("logistic", t, o);
        benchmark::DoNotOptimize(r.quality.chi2);
    }
}
BENCHMARK(BM_LogisticFit100Bootstrap100)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace
