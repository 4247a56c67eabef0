#include "solve/level_memory.hpp"

#include <cstdlib>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace hbvp::detail {
namespace {

constexpr std::size_t kHugePage = std::size_t{2} << 20;

}  // namespace

void* allocateLevelMemory(std::size_t bytes) {
  if (bytes < kHugePage) return ::operator new(bytes);
  // Whole huge pages hold the first floor(bytes / 2 MiB) * 2 MiB; the rest of the array stays
  // in small pages, so an array just over a multiple of 2 MiB does not touch (and zero) most
  // of one more huge page. The allocation itself is rounded up for aligned_alloc.
  const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
  void* p = std::aligned_alloc(kHugePage, rounded);
  if (p == nullptr) throw std::bad_alloc();
#if defined(MADV_HUGEPAGE)
  madvise(p, bytes / kHugePage * kHugePage, MADV_HUGEPAGE);  // advice: on failure, small pages
#endif
  return p;
}

void freeLevelMemory(void* p, std::size_t bytes) noexcept {
  if (bytes < kHugePage) {
    ::operator delete(p);
  } else {
    std::free(p);
  }
}

}  // namespace hbvp::detail
