// The process's budget of threads (parallel.hpp).
#include "kernels/threads.hpp"

#include <algorithm>
#include <atomic>
#include <thread>

namespace hbvp::detail {
namespace {

thread_local int t_threads = 1;
thread_local bool t_in_scope = false;

int hardwareThreads() {
  static const int n = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  return n;
}

// Hardware threads not claimed by a running solve (negative when solves run on more threads
// than there are).
std::atomic<int>& freeThreads() {
  static std::atomic<int> n{hardwareThreads()};
  return n;
}

std::atomic<std::size_t> g_parallel_nodes{kDefaultParallelNodes};

}  // namespace

std::size_t parallelNodes() {
  return g_parallel_nodes.load(std::memory_order_relaxed);
}
void setParallelNodes(std::size_t nodes) {
  g_parallel_nodes.store(nodes, std::memory_order_relaxed);
}

int solveThreads() {
  return t_threads;
}

ThreadScope::ThreadScope(int requested) : outer_(t_threads) {
  if (t_in_scope) {  // nested (a solve inside a solve): keep the outer threads
    threads_ = t_threads;
    claimed_ = -1;
    return;
  }
  const int hw = hardwareThreads();
  const int want = std::clamp(requested <= 0 ? hw : requested, 1, kMaxThreads);
  // Alone, a solve gets what it asks for (more threads than cores too: the tests do that);
  // beside others, what they left, and at least the caller's own thread.
  std::atomic<int>& pool = freeThreads();
  int have = pool.load(std::memory_order_relaxed);
  int take = 0;
  do {
    take = have >= hw ? want : std::clamp(have, 1, want);
  } while (!pool.compare_exchange_weak(have, have - take, std::memory_order_acq_rel));
  claimed_ = take;
  threads_ = take;
  t_threads = threads_;
  t_in_scope = true;
}

ThreadScope::~ThreadScope() {
  if (claimed_ < 0) return;  // nested
  freeThreads().fetch_add(claimed_, std::memory_order_acq_rel);
  t_threads = outer_;
  t_in_scope = false;
}

}  // namespace hbvp::detail
