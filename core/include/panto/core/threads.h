// How many threads panto's parallel loops take, and how their OpenMP threads wait.
//
// A flow run's threads meet at a barrier after every loop over the cells. OpenMP's default
// (libgomp's) is to spin there for 300 000 rounds before sleeping; when other processes hold
// the cores those spins steal the very time slices the late threads need, and a 2-core run
// beside two busy processes took 20 to 80 times longer than alone (docs/user_guide.md,
// "Performance"). A passive wait (sleep at once) costs 10-30 % on a quiet machine, where most
// barriers are met within microseconds, and is the fastest on a busy one. panto therefore
// chooses, unless the user has: a thread count from the cores this process may actually use,
// and, when it starts, a brief spin of 10 000 rounds (GOMP_SPINCOUNT=10000) if its threads find
// free cores, a passive wait if other processes already hold them.
#pragma once

#include <cstddef>
#include <functional>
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
// first value when that is set to a positive number; else the usable cores, shared out among
// the MPI ranks that mpirun started on this node (OMPI_COMM_WORLD_LOCAL_SIZE, or MPICH's
// MPI_LOCALNRANKS), so that ranks times threads never exceed the cores. `source` says which
// ("OMP_NUM_THREADS", "affinity mask", "cgroup CPU quota", "... / 2 MPI ranks on this node").
struct ThreadChoice {
  int threads = 1;
  std::string source;
  std::string Describe() const;  // "2 (affinity mask)"
};
ThreadChoice DefaultThreads();

// The threads for `requested` (> 0: that many; 0: DefaultThreads()).
int ResolveThreads(int requested);

// Runs body(0) ... body(n - 1) on `threads` threads (at most n; 1: in this thread), each index
// once, in no set order. The first exception a body throws is rethrown here once every thread
// has stopped taking work.
void ParallelFor(size_t n, int threads, const std::function<void(size_t)>& body);

// The environment OpenMP reads once, when its runtime starts: how long a waiting thread spins.
// The variable and value in effect: the user's (OMP_WAIT_POLICY, GOMP_SPINCOUNT or, for LLVM's
// runtime, KMP_BLOCKTIME, whichever is set first) or panto's.
struct WaitPolicy {
  std::string variable, value;
  bool chosen_by_user = false;
  std::string reason;  // why panto chose it
  // "GOMP_SPINCOUNT=10000 (panto's default: ...)" or "OMP_WAIT_POLICY=active (yours)"
  std::string Describe() const;
};
WaitPolicy ChooseWaitPolicy();
// panto's choice for `threads` threads on `cores` usable cores with `others_running` threads
// of other processes running: a brief spin if the threads fit beside the others, else passive.
WaitPolicy PantoWaitPolicy(int threads, int cores, int others_running);
// Threads of other processes running now: /proc/stat's procs_running less this one, the least
// of three looks 5 ms apart (a momentary spike is not a busy machine); 0 if unknown.
int OtherRunningThreads();

// Called first thing in main, before any OpenMP region: when the user chose no wait policy,
// sets panto's in the environment and re-executes the program (OpenMP has read its environment
// by the time main runs, so setting it is not enough). Returns only if no re-execution was
// needed, or if it failed (then the run goes on with OpenMP's default). PANTO_REEXEC=0 turns
// it off.
void ApplyWaitPolicy(char** argv);

}  // namespace panto
