// Threads and the OpenMP wait policy chosen for the user (panto/core/threads.h).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <string>
#include <tuple>

#include "panto/core/error.h"
#include "panto/core/threads.h"

namespace panto {
namespace {

// Sets (or, with nullptr, unsets) a variable for one test and puts the old value back.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old, had_ = true;
    value ? setenv(name, value, 1) : unsetenv(name);
  }
  ~ScopedEnv() { had_ ? setenv(name_, old_.c_str(), 1) : unsetenv(name_); }

 private:
  const char* name_;
  std::string old_;
  bool had_ = false;
};

TEST(Threads, UsableCoresAreThoseOfTheAffinityMaskCappedByAQuota) {
  const UsableCores u = FindUsableCores();
  EXPECT_GE(u.affinity, 1);
  EXPECT_GE(u.quota, 0);
  EXPECT_LE(u.cores(), u.affinity);
  if (u.quota > 0) {
    EXPECT_LE(u.cores(), u.quota);
  }
  UsableCores capped{8, 3};
  EXPECT_EQ(capped.cores(), 3);
  UsableCores uncapped{2, 0};
  EXPECT_EQ(uncapped.cores(), 2);
}

TEST(Threads, OmpNumThreadsWinsThenTheCoresSharedAmongMpiRanks) {
  const ScopedEnv no_mpi("OMPI_COMM_WORLD_LOCAL_SIZE", nullptr),
      no_mpich("MPI_LOCALNRANKS", nullptr);
  {
    const ScopedEnv omp("OMP_NUM_THREADS", "3,2");  // nested levels: the outer loops' first
    EXPECT_EQ(DefaultThreads().threads, 3);
    EXPECT_EQ(DefaultThreads().source, "OMP_NUM_THREADS");
    EXPECT_EQ(ResolveThreads(0), 3);
    EXPECT_EQ(ResolveThreads(5), 5);  // a case's own count is its own
  }
  const ScopedEnv no_omp("OMP_NUM_THREADS", nullptr);
  const int cores = FindUsableCores().cores();
  EXPECT_EQ(DefaultThreads().threads, cores);
  {
    const ScopedEnv ranks("OMPI_COMM_WORLD_LOCAL_SIZE", "2");
    const ThreadChoice c = DefaultThreads();
    EXPECT_EQ(c.threads, std::max(1, cores / 2));
    EXPECT_NE(c.source.find("2 MPI ranks on this node"), std::string::npos) << c.source;
  }
  {
    const ScopedEnv ranks("MPI_LOCALNRANKS", "64");  // more ranks than cores: one thread each
    EXPECT_EQ(DefaultThreads().threads, 1);
  }
}

TEST(Threads, PantoSpinsBrieflyOnFreeCoresAndWaitsPassivelyOnTakenOnes) {
  for (const auto& [threads, cores, others, passive] : {std::tuple{2, 2, 0, false},
                                                        {2, 2, 1, true},
                                                        {2, 2, 2, true},
                                                        {2, 4, 2, false},
                                                        {1, 2, 5, false},
                                                        {4, 4, 1, true}}) {
    const WaitPolicy p = PantoWaitPolicy(threads, cores, others);
    EXPECT_EQ(p.variable, passive ? "OMP_WAIT_POLICY" : "GOMP_SPINCOUNT")
        << threads << " threads on " << cores << " cores beside " << others;
    EXPECT_EQ(p.value, passive ? "PASSIVE" : "10000");
    EXPECT_FALSE(p.chosen_by_user);
    EXPECT_FALSE(p.reason.empty());
  }
  EXPECT_GE(OtherRunningThreads(), 0);
}

TEST(Threads, TheUsersWaitPolicyIsKeptAndPantosIsABriefSpin) {
  const ScopedEnv marker("PANTO_SET_WAIT_POLICY", nullptr), kmp("KMP_BLOCKTIME", nullptr);
  {
    // One thread has no barrier to wait at beside anyone: a brief spin whatever else runs.
    const ScopedEnv none("OMP_WAIT_POLICY", nullptr), spin("GOMP_SPINCOUNT", nullptr),
        one("OMP_NUM_THREADS", "1");
    const WaitPolicy p = ChooseWaitPolicy();
    EXPECT_FALSE(p.chosen_by_user);
    EXPECT_EQ(p.variable, "GOMP_SPINCOUNT");
    EXPECT_EQ(p.value, "10000");
    EXPECT_NE(p.Describe().find("panto's default"), std::string::npos);
  }
  {
    const ScopedEnv active("OMP_WAIT_POLICY", "active");
    const WaitPolicy p = ChooseWaitPolicy();
    EXPECT_TRUE(p.chosen_by_user);
    EXPECT_EQ(p.value, "active");
    EXPECT_NE(p.Describe().find("yours"), std::string::npos);
  }
  {
    const ScopedEnv none("OMP_WAIT_POLICY", nullptr), spin("GOMP_SPINCOUNT", "10000");
    EXPECT_TRUE(ChooseWaitPolicy().chosen_by_user);
  }
  {
    // What panto set in a re-executed program (or a panto it started) is reported as panto's.
    const ScopedEnv none("OMP_WAIT_POLICY", nullptr), spin("GOMP_SPINCOUNT", "10000"),
        ours("PANTO_SET_WAIT_POLICY", "1");
    EXPECT_FALSE(ChooseWaitPolicy().chosen_by_user);
  }
}

}  // namespace
}  // namespace panto

namespace panto {
namespace {

TEST(ParallelFor, RunsEachIndexOnceAndRethrowsTheFirstError) {
  for (int threads : {1, 2, 3}) {
    std::vector<std::atomic<int>> count(50);
    ParallelFor(count.size(), threads, [&](size_t i) { ++count[i]; });
    for (const auto& c : count) EXPECT_EQ(c.load(), 1) << threads << " threads";
    EXPECT_THROW(ParallelFor(10, threads,
                             [](size_t i) {
                               if (i == 3) throw Error("index 3 failed");
                             }),
                 Error);
  }
  ParallelFor(0, 2, [](size_t) { ADD_FAILURE() << "no index to run"; });
}

}  // namespace
}  // namespace panto
