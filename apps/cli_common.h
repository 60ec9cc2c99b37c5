// What the panto commands share: exit codes and the lines every command prints the same way.
#pragma once

#include <string>
#include <vector>

namespace panto::cli {

// Exit codes: 0 success; 1 a numerical failure (reported in the summary); 2 bad input.
inline constexpr int kExitFailure = 1;
inline constexpr int kExitBadInput = 2;

// How the flow's loops are run: threads and the OpenMP wait policy (docs/user_guide.md,
// "Performance"); `requested` is flow.time.threads (0: automatic).
void PrintThreads(int requested);
// Each warning as one "panto: warning: ..." line on stderr.
void PrintWarnings(const std::vector<std::string>& warnings);

}  // namespace panto::cli
