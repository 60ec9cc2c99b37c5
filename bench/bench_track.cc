// Speed of the car body's roof motion for an 800 m run at 360 km/h: track synthesis (TB/T
// 3352, seed 1, 2^17-point FFT) plus the 10-DOF vertical vehicle over the 200 m lead-in and
// the run, roof sampled at 1 kHz. Target (issue 6): under 0.2 s wall on one core.
#include "bench_common.h"

static void BM_TrackAndVehicle360(benchmark::State& state) {
  const panto::Case c = panto::bench::ExampleCase("open_air_360_vibration");
  long steps = 0;
  for (auto _ : state) {
    const panto::TrackResult r = panto::RunTrack(c, "");
    benchmark::DoNotOptimize(r.summary);
    steps = r.summary.integrator.steps;
  }
  state.counters["cvode_steps"] = static_cast<double>(steps);
}
BENCHMARK(BM_TrackAndVehicle360)->Unit(benchmark::kMillisecond)->MinTime(2.0);

static void BM_OpenAirPassage360WithVibration(benchmark::State& state) {
  panto::bench::RunExample(state, "open_air_360_vibration");
}
BENCHMARK(BM_OpenAirPassage360WithVibration)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_MAIN();
