#pragma once
// The threads of a solve and the process's budget of them (parallel.cpp); the passes that use
// them are in parallel.hpp.
#include <cstddef>

namespace hbvp::detail {

/// The most threads one solve uses (and bands a pass is split into).
inline constexpr int kMaxThreads = 64;

/// Threads the kernels of the solve running on this thread may use: 1 outside a solve.
int solveThreads();

/// Claims `requested` threads (0: all hardware threads) for the solve on this thread, from a
/// budget of the hardware threads shared by every thread of the process, so that callers
/// solving on several threads at once do not oversubscribe the cores: a solve alone gets what
/// it asks for, one beside others what they left, at least 1 (its caller's thread). Nested
/// scopes keep the outer scope's threads.
class ThreadScope {
 public:
  explicit ThreadScope(int requested);
  ~ThreadScope();
  ThreadScope(const ThreadScope&) = delete;
  ThreadScope& operator=(const ThreadScope&) = delete;
  int threads() const { return threads_; }

 private:
  int threads_ = 1;
  int claimed_ = 0;  // taken from the budget (the caller's thread included); -1: nested
  int outer_ = 1;
};

/// Below this many nodes (rows x nodes per row) a pass runs on one thread: waking the team
/// for a pass costs more than the pass saves below about half a million nodes
/// (docs/threads.md).
inline constexpr std::size_t kDefaultParallelNodes = std::size_t{1} << 19;
/// The threshold in force; setParallelNodes changes it (tests, to run the parallel passes on
/// small levels; not while a solve runs).
std::size_t parallelNodes();
void setParallelNodes(std::size_t nodes);

}  // namespace hbvp::detail
