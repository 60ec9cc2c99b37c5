#include "panto/core/threads.h"

#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace panto {

namespace {

const char* Env(const char* name) {
  const char* v = std::getenv(name);
  return v && *v ? v : nullptr;
}

// Cores allowed by a quota of `quota` microseconds per `period`; 0 for none.
int QuotaCores(double quota, double period) {
  if (!(quota > 0 && period > 0)) return 0;
  return std::max(1, static_cast<int>(std::ceil(quota / period - 1e-9)));
}

// The cgroup paths of this process: v2's ("0::/path") and v1's cpu controller's.
void CgroupPaths(std::string* v2, std::string* v1_cpu) {
  std::ifstream in("/proc/self/cgroup");
  for (std::string line; std::getline(in, line);) {
    const size_t a = line.find(':'), b = line.find(':', a + 1);
    if (a == std::string::npos || b == std::string::npos) continue;
    const std::string controllers = line.substr(a + 1, b - a - 1), path = line.substr(b + 1);
    if (line.compare(0, a, "0") == 0 && controllers.empty()) *v2 = path;
    std::stringstream list(controllers);
    for (std::string c; std::getline(list, c, ',');)
      if (c == "cpu") *v1_cpu = path;
  }
}

int CgroupQuotaCores() {
  std::string v2, v1;
  CgroupPaths(&v2, &v1);
  // A container sees its own cgroup at the mount's root: try the listed path, then the root.
  for (const std::string& dir : {"/sys/fs/cgroup" + v2, std::string("/sys/fs/cgroup")}) {
    std::ifstream max(dir + "/cpu.max");
    std::string quota;
    double period = 0;
    if (max >> quota >> period)
      return quota == "max" ? 0 : QuotaCores(std::atof(quota.c_str()), period);
  }
  for (const std::string& root :
       {std::string("/sys/fs/cgroup/cpu"), std::string("/sys/fs/cgroup/cpu,cpuacct")})
    for (const std::string& dir : {root + v1, root}) {
      std::ifstream q(dir + "/cpu.cfs_quota_us"), p(dir + "/cpu.cfs_period_us");
      double quota = 0, period = 0;
      if (q >> quota && p >> period) return QuotaCores(quota, period);
    }
  return 0;
}

}  // namespace

UsableCores FindUsableCores() {
  UsableCores u;
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0)
    u.affinity = std::max(1, CPU_COUNT(&set));
  else
    u.affinity = std::max(1, static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN)));
  u.quota = CgroupQuotaCores();
  return u;
}

std::string ThreadChoice::Describe() const { return std::to_string(threads) + " (" + source + ")"; }

ThreadChoice DefaultThreads() {
  if (const char* omp = Env("OMP_NUM_THREADS")) {
    // A list ("4,2") sets nested levels: the first is the outer loops'.
    const int n = std::atoi(omp);
    if (n > 0) return {n, "OMP_NUM_THREADS"};
  }
  const UsableCores u = FindUsableCores();
  ThreadChoice choice = u.quota > 0 && u.quota < u.affinity
                            ? ThreadChoice{u.quota, "cgroup CPU quota"}
                            : ThreadChoice{u.affinity, "affinity mask"};
  for (const char* name : {"OMPI_COMM_WORLD_LOCAL_SIZE", "MPI_LOCALNRANKS"}) {
    const char* ranks = Env(name);
    const int n = ranks ? std::atoi(ranks) : 0;
    if (n > 1) {
      choice.threads = std::max(1, choice.threads / n);
      choice.source += " / " + std::to_string(n) + " MPI ranks on this node";
      break;
    }
  }
  return choice;
}

int ResolveThreads(int requested) { return requested > 0 ? requested : DefaultThreads().threads; }

std::string WaitPolicy::Describe() const {
  if (chosen_by_user) return variable + "=" + value + " (yours)";
  return variable + "=" + value + " (panto's default: " + reason + ")";
}

// Marks a wait policy panto set itself, so that the re-executed program (and any panto it
// starts) reports it as panto's, not the user's.
constexpr const char* kSetByPanto = "PANTO_SET_WAIT_POLICY";

WaitPolicy PantoWaitPolicy(int threads, int cores, int others_running) {
  // Measured (bench/busy_machine.sh, docs/user_guide.md): on free cores 10 000 rounds keep
  // OpenMP's speed (the cylinder's step 3 % faster in ten paired runs, 1000 rounds 5 % slower),
  // where a passive wait loses 10-30 %; beside busy processes a passive wait comes nearest the
  // fair share (2.1 times alone on 2 cores beside two), where 10 000 rounds took 2-8 times and
  // libgomp's 300 000 took 4-80 times. A load that arrives after the start meets the spin.
  if (threads > 1 && others_running + threads > cores)
    return {"OMP_WAIT_POLICY", "PASSIVE", false,
            "sleep at once: " + std::to_string(others_running) +
                " threads of other processes were running on " + std::to_string(cores) + " cores"};
  return {"GOMP_SPINCOUNT", "10000", false, "spin briefly, then sleep"};
}

int OtherRunningThreads() {
  int least = -1;
  for (int look = 0; look < 3; ++look) {
    if (look > 0) usleep(5000);
    std::ifstream in("/proc/stat");
    int running = -1;
    for (std::string key; in >> key;) {
      if (key == "procs_running") {
        in >> running;
        break;
      }
      in.ignore(1 << 20, '\n');
    }
    if (running < 1) return 0;
    least = least < 0 ? running - 1 : std::min(least, running - 1);
  }
  return std::max(0, least);
}

WaitPolicy ChooseWaitPolicy() {
  const bool ours = Env(kSetByPanto) != nullptr;
  for (const char* name : {"OMP_WAIT_POLICY", "GOMP_SPINCOUNT", "KMP_BLOCKTIME"})
    if (const char* v = Env(name)) {
      WaitPolicy p{name, v, !ours, ""};
      if (ours) p.reason = Env("PANTO_WAIT_REASON") ? Env("PANTO_WAIT_REASON") : "set at start";
      return p;
    }
  return PantoWaitPolicy(DefaultThreads().threads, FindUsableCores().cores(),
                         OtherRunningThreads());
}

void ApplyWaitPolicy(char** argv) {
  const WaitPolicy policy = ChooseWaitPolicy();
  if (policy.chosen_by_user || Env(kSetByPanto)) return;
  if (const char* off = Env("PANTO_REEXEC"); off && std::string(off) == "0") return;
  setenv(policy.variable.c_str(), policy.value.c_str(), 1);
  setenv(kSetByPanto, "1", 1);
  setenv("PANTO_WAIT_REASON", policy.reason.c_str(), 1);
  // The re-executed program finds the variable set and runs on; should exec fail (no /proc),
  // the run goes on with OpenMP's default wait, which is only slower on a busy machine.
  execv("/proc/self/exe", argv);
}

void ParallelFor(size_t n, int threads, const std::function<void(size_t)>& body) {
  const size_t workers = std::min(n, static_cast<size_t>(std::max(1, threads)));
  if (workers <= 1) {
    for (size_t i = 0; i < n; ++i) body(i);
    return;
  }
  std::atomic<size_t> next{0};
  std::atomic<bool> stop{false};
  std::exception_ptr error;
  std::mutex mutex;
  auto work = [&] {
    for (size_t i; !stop && (i = next++) < n;) {
      try {
        body(i);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        stop = true;
      }
    }
  };
  std::vector<std::thread> pool;
  for (size_t w = 1; w < workers; ++w) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace panto
