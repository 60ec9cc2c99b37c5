// The parts of a sweep point of data/sweeps/speed_tunnel_area.yaml (the paper's tunnel case
// under the surrogate at 360 km/h, 70 m^2): loading and validating its case, and the whole
// point (the 1D tunnel flow, the passage, the statistics). The whole sweep is timed by
// bench/time_sweep.sh (target: the 306 points under 60 s on 2 cores).
#include "bench_common.h"
#include "panto/cases/sweep.h"

namespace {
panto::SweepSpec ExampleSweep() {
  return panto::LoadSweep(std::string(PANTO_SOURCE_DIR) + "/data/sweeps/speed_tunnel_area.yaml");
}
// The point at 360 km/h and 70 m^2 (the paper's).
panto::SweepPoint PaperPoint(const panto::SweepSpec& spec) {
  for (const auto& p : panto::SweepPoints(spec))
    if (std::abs(p.values[0] * 3.6 - 360.0) < 1e-9 && p.values[1] == 70.0) return p;
  return {};
}
}  // namespace

static void BM_SweepPointCaseLoad(benchmark::State& state) {
  const panto::SweepSpec spec = ExampleSweep();
  const panto::SweepPoint p = PaperPoint(spec);
  for (auto _ : state) {
    const panto::Case c = panto::LoadCase(spec.base_case, panto::PointOverrides(spec, p));
    benchmark::DoNotOptimize(c.options.run.speed_mps);
  }
}
BENCHMARK(BM_SweepPointCaseLoad)->Unit(benchmark::kMillisecond);

static void BM_SweepPoint(benchmark::State& state) {
  const panto::SweepSpec spec = ExampleSweep();
  const panto::SweepPoint p = PaperPoint(spec);
  for (auto _ : state) {
    const panto::SweepRow row = panto::RunSweepPoint(spec, p, "");
    benchmark::DoNotOptimize(row.results);
  }
}
BENCHMARK(BM_SweepPoint)->Unit(benchmark::kMillisecond)->MinTime(3.0);
