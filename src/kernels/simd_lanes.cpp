// The width the vector kernels run on (simd.hpp): chosen once from the CPU, changed only by
// setLanes.
#include <atomic>
#include <stdexcept>
#include <string>
#include <vector>

#include "kernels/simd.hpp"

namespace hbvp::detail::simd {
namespace {

int detectWidest() {
#if defined(__x86_64__)
  __builtin_cpu_init();
  if (__builtin_cpu_supports("x86-64-v4")) return 8;
  if (__builtin_cpu_supports("x86-64-v3")) return 4;
#endif
  return 2;
}

std::atomic<int>& current() {
  static std::atomic<int> lanes{widestLanes()};
  return lanes;
}

}  // namespace

int widestLanes() {
  static const int widest = detectWidest();
  return widest;
}

std::vector<int> runnableLanes() {
  std::vector<int> out;
  for (int n : {8, 4, 2}) {
    if (n <= widestLanes()) out.push_back(n);
  }
  return out;
}

int lanes() {
  return current().load(std::memory_order_relaxed);
}

void setLanes(int n) {
  if ((n != 2 && n != 4 && n != 8) || n > widestLanes()) {
    throw std::invalid_argument("simd::setLanes: " + std::to_string(n) +
                                " lanes; this CPU runs 2 to " + std::to_string(widestLanes()));
  }
  current().store(n, std::memory_order_relaxed);
}

}  // namespace hbvp::detail::simd
