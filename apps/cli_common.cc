// What the panto commands share (cli_common.h).
#include "cli_common.h"

#include <cstdio>

#include "panto/core/threads.h"

namespace panto::cli {

void PrintThreads(int requested) {
  const panto::ThreadChoice choice = panto::DefaultThreads();
  const std::string threads =
      requested > 0 ? std::to_string(requested) + " (flow.time.threads)" : choice.Describe();
  std::printf("threads: %s; OpenMP wait: %s\n", threads.c_str(),
              panto::ChooseWaitPolicy().Describe().c_str());
}

void PrintWarnings(const std::vector<std::string>& warnings) {
  for (const auto& w : warnings) std::fprintf(stderr, "panto: warning: %s\n", w.c_str());
}

}  // namespace panto::cli
