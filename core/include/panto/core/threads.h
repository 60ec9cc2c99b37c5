// How many threads panto's parallel loops take, and how their OpenMP threads wait.
//
// A flow run's threads meet at a barrier after every loop over the cells. OpenMP's default is
// to spin there for a while before sleeping; when other processes hold the cores those spins
// steal the very time slices the late threads need, and a 2-core run beside two busy processes
// took 20 times longer than alone (docs/user_guide.md, "Performance"). panto therefore chooses,
// unless the user has: a thread count from the cores this process may actually use, and a
// passive wait.
#pragma once

#include <string>

namespace panto {

// The cores this process may run on: its CPU affinity mask, capped by a cgroup CPU quota
// (cgroup v2 cpu.max, or v1 cpu.cfs_quota_us / cpu.cfs_period_us, rounded up); at least 1.
struct UsableCores {
  int affinity = 1;  // CPUs in the affinity mask
  int quota = 0;     // cores the cgroup quota allows, 0 = no quota
  int cores() const { return quota > 0 && quota < affinity ? quota : affinity; }
};
UsableCores FindUsableCores();

// The threads a computation takes when its options say 0 ("automatic"): OMP_NUM_THREADS's
// first value when that is set to a positive number, else the usable cores. `source` says
// which ("OMP_NUM_THREADS", "affinity mask", "cgroup quota").
struct ThreadChoice {
  int threads = 1;
  std::string source;
  std::string Describe() const;  // "2 (affinity mask)"
};
ThreadChoice DefaultThreads();

// The threads for `requested` (> 0: that many; 0: DefaultThreads()).
int ResolveThreads(int requested);

// The environment OpenMP reads once, when its runtime starts: the wait policy. Returns the
// variable and value panto would set ("OMP_WAIT_POLICY", "PASSIVE"), or an empty name when
// the user has already chosen (OMP_WAIT_POLICY or GOMP_SPINCOUNT set).
struct WaitPolicy {
  std::string variable, value;
  bool chosen_by_user = false;
  std::string Describe() const;  // "passive (set by panto)" or "OMP_WAIT_POLICY=active (yours)"
};
WaitPolicy ChooseWaitPolicy();

// Called first thing in main, before any OpenMP region: when the user chose no wait policy,
// sets panto's in the environment and re-executes the program (OpenMP has read its environment
// by the time main runs, so setting it is not enough). Returns only if no re-execution was
// needed, or if it failed (then the run goes on with OpenMP's default). PANTO_REEXEC=0 turns
// it off.
void ApplyWaitPolicy(char** argv);

}  // namespace panto
