// Modal analysis time against the number of rfes (10 modes), automatic method choice (dense up
// to ModalOptions::dense_threshold, sparse O(n) Lanczos above) and each path forced. Boom: the
// default onshore boom (30 m, 8000 kg uniform + 500 kg tip, EI = 1.5e9 N m^2).
// Run: build/<dir>/benchmarks/modal_benchmark --benchmark_min_time=0.2
#include <benchmark/benchmark.h>

#include "modal/modal_analysis.h"
#include "crane/onshore/onshore_params.h"
#include "rfe/rfe_model.h"

namespace {

using rfekit::modal::EigenMethod;

// The built-in model's boom (docs/onshore-crane.md) divided into n segments.
rfekit::rfe::RfeModel Boom(int n) {
  rfekit::rfe::BeamSpec spec = rfekit::crane::onshore::OnshoreCraneParams::DefaultBoom();
  spec.elements = n;
  return rfekit::rfe::RfeModel::Build(spec);
}

void Run(benchmark::State& state, EigenMethod method) {
  const rfekit::rfe::RfeModel model = Boom(static_cast<int>(state.range(0)));
  rfekit::modal::ModalOptions options;
  options.method = method;
  int products = 0;
  for (auto _ : state) {
    const rfekit::modal::ModalResult r = rfekit::modal::ModalAnalysis(model, 10, options);
    if (!r.Ok()) state.SkipWithError(r.message.c_str());
    products = r.operator_products;
    benchmark::DoNotOptimize(r.omega.data());
  }
  state.counters["operator_products"] = products;
  state.SetComplexityN(state.range(0));
}

void BM_ModalAuto(benchmark::State& state) { Run(state, EigenMethod::kAuto); }
void BM_ModalSparse(benchmark::State& state) { Run(state, EigenMethod::kSparse); }
void BM_ModalDense(benchmark::State& state) { Run(state, EigenMethod::kDense); }

void BM_BuildModel(benchmark::State& state) {
  for (auto _ : state) {
    benchmark::DoNotOptimize(Boom(static_cast<int>(state.range(0))).DampingBeta());
  }
  state.SetComplexityN(state.range(0));
}

BENCHMARK(BM_ModalAuto)->Arg(20)->Arg(50)->Arg(100)->Arg(200)->Arg(500)->Arg(1000)->Arg(2000)
    ->Arg(4000)->Arg(5000)->Unit(benchmark::kMillisecond)->Complexity();
BENCHMARK(BM_ModalSparse)->Arg(50)->Arg(100)->Arg(200)->Arg(500)->Arg(1000)->Arg(2000)->Arg(4000)
    ->Arg(5000)->Unit(benchmark::kMillisecond)->Complexity(benchmark::oN);
BENCHMARK(BM_ModalDense)->Arg(20)->Arg(50)->Arg(100)->Arg(200)->Arg(400)->Arg(800)
    ->Unit(benchmark::kMillisecond)->Complexity(benchmark::oNCubed);
BENCHMARK(BM_BuildModel)->Arg(20)->Arg(200)->Arg(2000)->Arg(5000)->Unit(benchmark::kMillisecond)
    ->Complexity(benchmark::oN);

}  // namespace

BENCHMARK_MAIN();
