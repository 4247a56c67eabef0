#include "solve/level_memory.hpp"

#include <cstdlib>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace hbvp::detail {
namespace {

constexpr std::size_t kHugePage = std::size_t{2} << 20;
constexpr std::size_t kHugeFrom = std::size_t{1} << 20;  // smaller arrays: ordinary memory

}  // namespace

void* allocateLevelMemory(std::size_t bytes) {
  if (bytes < kHugeFrom) return ::operator new(bytes);
  const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
  void* p = std::aligned_alloc(kHugePage, rounded);
  if (p == nullptr) throw std::bad_alloc();
#if defined(MADV_HUGEPAGE)
  madvise(p, rounded, MADV_HUGEPAGE);  // advice only: on failure the pages are just small
#endif
  return p;
}

void freeLevelMemory(void* p, std::size_t bytes) noexcept {
  if (bytes < kHugeFrom) {
    ::operator delete(p);
  } else {
    std::free(p);
  }
}

}  // namespace hbvp::detail
