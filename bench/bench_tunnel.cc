// Speed of the 1D train-tunnel flow for the paper's passage: a three-car train through the
// 480 m, 70 m^2 tunnel over an 800 m run at 360 km/h, 1 m cells, pantograph inflow, probes
// and train points sampled at 1 kHz. Target: at most 0.1 s on one core (a sweep point's
// share), with the same bits as before the kernels were vectorised.
#include "bench_common.h"

static void BM_TunnelPassage360(benchmark::State& state) {
  const panto::Case c = panto::bench::ExampleCase("paper_tunnel_360");
  long steps = 0;
  for (auto _ : state) {
    const panto::TunnelResult r = panto::RunTunnel(c, "");
    benchmark::DoNotOptimize(r.summary);
    steps = r.summary.report.grid.steps;
  }
  state.counters["flow_steps"] = static_cast<double>(steps);
}
BENCHMARK(BM_TunnelPassage360)->Unit(benchmark::kMillisecond)->MinTime(2.0);

static void BM_TunnelRun360(benchmark::State& state) {
  panto::bench::RunExample(state, "paper_tunnel_360");
}
BENCHMARK(BM_TunnelRun360)->Unit(benchmark::kMillisecond)->MinTime(2.0);
