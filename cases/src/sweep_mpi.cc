// The sweep's transports: a single process, or MPI ranks (OpenMPI from Debian; optional at build
// time). Only the main thread of a rank calls MPI (MPI_THREAD_FUNNELED): the point threads hand
// their rows to it.
#include <cstdlib>
#include <string>

#include "panto/cases/sweep.h"
#include "panto/core/error.h"

#ifdef PANTO_HAVE_MPI
// The C interface only (OpenMPI and MPICH would otherwise pull in their C++ bindings).
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

namespace panto {

namespace {

class LocalTransport final : public SweepTransport {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  void Send(const std::string&, bool) override {}
  bool Poll(std::string*, bool*) override { return false; }
  void Broadcast(std::string*) override {}
  std::string Describe() const override { return "1 process"; }
};

// Whether mpirun (or another process manager) started this process: only then is MPI started,
// so a plain `panto sweep` never pays for, or prints anything about, MPI.
bool StartedByMpirun() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(v)) return true;
  return false;
}

#ifdef PANTO_HAVE_MPI
constexpr int kRowTag = 1, kDoneTag = 2;

class MpiTransport final : public SweepTransport {
 public:
  MpiTransport() {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    PANTO_CHECK(provided >= MPI_THREAD_FUNNELED,
                "MPI: the library does not allow threads beside MPI (MPI_THREAD_FUNNELED)");
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  ~MpiTransport() override { MPI_Finalize(); }
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  void Send(const std::string& row, bool done) override {
    MPI_Send(row.data(), static_cast<int>(row.size()), MPI_CHAR, 0, done ? kDoneTag : kRowTag,
             MPI_COMM_WORLD);
  }
  bool Poll(std::string* row, bool* from_done) override {
    int flag = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
    if (!flag) return false;
    int n = 0;
    MPI_Get_count(&status, MPI_CHAR, &n);
    row->assign(static_cast<size_t>(n), '\0');
    MPI_Recv(row->data(), n, MPI_CHAR, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
             MPI_STATUS_IGNORE);
    *from_done = status.MPI_TAG == kDoneTag;
    return true;
  }
  void Broadcast(std::string* text) override {
    long n = static_cast<long>(text->size());
    MPI_Bcast(&n, 1, MPI_LONG, 0, MPI_COMM_WORLD);
    text->resize(static_cast<size_t>(n));
    MPI_Bcast(text->data(), static_cast<int>(n), MPI_CHAR, 0, MPI_COMM_WORLD);
  }
  void Abort(int code) override { MPI_Abort(MPI_COMM_WORLD, code); }
  std::string Describe() const override { return std::to_string(size_) + " MPI ranks"; }

 private:
  int rank_ = 0, size_ = 1;
};
#endif

}  // namespace

bool SweepHasMpi() {
#ifdef PANTO_HAVE_MPI
  return true;
#else
  return false;
#endif
}

std::unique_ptr<SweepTransport> MakeSweepTransport() {
#ifdef PANTO_HAVE_MPI
  if (StartedByMpirun()) return std::make_unique<MpiTransport>();
#else
  PANTO_CHECK(!StartedByMpirun(),
              "panto sweep: started by mpirun, but this panto was built without MPI "
              "(install libopenmpi-dev and rebuild)");
#endif
  return std::make_unique<LocalTransport>();
}

}  // namespace panto
