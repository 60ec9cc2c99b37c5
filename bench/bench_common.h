// Shared by the benchmarks: a whole `panto run` of an example case, in memory.
#pragma once

#include <benchmark/benchmark.h>

#include <string>

#include "panto/cases/run.h"
#include "panto/cases/track.h"
#include "panto/cases/tunnel_run.h"

namespace panto::bench {

inline Case ExampleCase(const char* name) {
  return LoadCase(std::string(PANTO_SOURCE_DIR) + "/data/cases/" + name + ".yaml", {});
}

// Times RunCase on the example case `name`, reporting CVODE's steps of the last run.
inline void RunExample(benchmark::State& state, const char* name) {
  const Case c = ExampleCase(name);
  long steps = 0;
  for (auto _ : state) {
    const RunResult r = RunCase(c, "");
    benchmark::DoNotOptimize(r.summary);
    steps = r.summary.passage.integrator.steps;
  }
  state.counters["cvode_steps"] = static_cast<double>(steps);
}

}  // namespace panto::bench
