#include "kernels/level_memory.hpp"

#include <cstdint>
#include <cstdlib>
#include <mutex>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace hbvp::detail {
namespace {

constexpr std::size_t kHugePage = std::size_t{2} << 20;
constexpr std::size_t kAlign = 64;  // a cache line, and the vector kernels' 8 doubles
// Arrays of at least this size share slabs; smaller ones (coarse levels near the bottom, a few
// pages at most) come from the heap.
constexpr std::size_t kSlabMin = std::size_t{16} << 10;
// A large array's tail shorter than this stays in small pages (allocateLevelMemory).
constexpr std::size_t kSmallTail = std::size_t{64} << 10;

void adviseHuge([[maybe_unused]] void* p, [[maybe_unused]] std::size_t bytes) {
#if defined(MADV_HUGEPAGE)
  if (bytes > 0) madvise(p, bytes, MADV_HUGEPAGE);  // advice: on failure, small pages
#endif
}

// Arrays from kSlabMin up to a slab's payload are carved in order from 2 MiB slabs, each
// 2 MiB-aligned and advised for one huge page, so that a fresh process pays one huge-page
// fault per 2 MiB rather than one fault per 4 KiB (measured on the development VM: 2.8 ms
// against 0.075 ms per MB first touched; a fresh `hbvp plan` spent most of its solve in page
// faults). A slab's header counts its live arrays; when the last is freed the slab goes back to
// the heap, except the one being carved, which is reused from its start. The pool keeps no
// memory of its own between solves: what solves reuse is kept by its owner (a Solver's levels,
// the thread's workspace of hbvp::solve()), whose arrays keep their slabs live.
struct Slab {
  std::size_t used;  // bytes from the slab's start, header included
  std::size_t live;  // arrays not yet freed
};
constexpr std::size_t kHeader = (sizeof(Slab) + kAlign - 1) / kAlign * kAlign;
constexpr std::size_t kPayload = kHugePage - kHeader;

class SlabPool {
 public:
  void* allocate(std::size_t bytes) {
    const std::size_t need = (bytes + kAlign - 1) / kAlign * kAlign;
    const std::lock_guard<std::mutex> lock(mutex_);
    if (current_ == nullptr || current_->used + need > kHugePage) current_ = fresh();
    char* p = reinterpret_cast<char*>(current_) + current_->used;
    current_->used += need;
    ++current_->live;
    return p;
  }
  void free(void* p) noexcept {
    Slab* s = reinterpret_cast<Slab*>(reinterpret_cast<std::uintptr_t>(p) & ~(kHugePage - 1));
    const std::lock_guard<std::mutex> lock(mutex_);
    if (--s->live > 0) return;
    if (s == current_) {
      s->used = kHeader;  // reuse from the start
    } else {
      std::free(s);
      --slabs_;
    }
  }
  std::size_t heldBytes() {
    const std::lock_guard<std::mutex> lock(mutex_);
    return slabs_ * kHugePage;
  }

 private:
  Slab* fresh() {
    void* m = std::aligned_alloc(kHugePage, kHugePage);
    if (m == nullptr) throw std::bad_alloc();
    adviseHuge(m, kHugePage);
    ++slabs_;
    return new (m) Slab{kHeader, 0};
  }
  std::mutex mutex_;
  Slab* current_ = nullptr;
  std::size_t slabs_ = 0;  // slabs allocated and not freed, the current one included
};

SlabPool& pool() {
  static SlabPool* p = new SlabPool;  // never destroyed: arrays may outlive static destruction
  return *p;
}

// The bytes allocated for an array of `bytes` of 2 MiB and more (aligned_alloc needs whole
// multiples of the alignment).
constexpr std::size_t wholeHugePages(std::size_t bytes) {
  return (bytes + kHugePage - 1) / kHugePage * kHugePage;
}

// AddressSanitizer checks each array's bounds, and use after free, only when it has an
// allocation of its own: no slabs there.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSlabs = false;
#else
constexpr bool kSlabs = true;
#endif

bool inSlab(std::size_t bytes) {
  return kSlabs && bytes >= kSlabMin && bytes <= kPayload;
}

}  // namespace

void* allocateLevelMemory(std::size_t bytes) {
  if (inSlab(bytes)) return pool().allocate(bytes);
  if (bytes < kHugePage) return ::operator new(bytes);
  // The allocation is rounded up to whole huge pages for aligned_alloc. Its last huge page is
  // advised too unless the array's tail in it is under kSmallTail: 64 KiB of small-page
  // faults cost about what one huge page's fault and zeroing do (2.8 against 0.075 ms per MB,
  // above).
  const std::size_t rounded = wholeHugePages(bytes);
  void* p = std::aligned_alloc(kHugePage, rounded);
  if (p == nullptr) throw std::bad_alloc();
  const std::size_t tail = bytes % kHugePage;
  adviseHuge(p, tail >= kSmallTail ? rounded : bytes - tail);
  return p;
}

void freeLevelMemory(void* p, std::size_t bytes) noexcept {
  if (inSlab(bytes)) {
    pool().free(p);
  } else if (bytes < kHugePage) {
    ::operator delete(p);
  } else {
    std::free(p);
  }
}

std::size_t slabBytesHeld() {
  return pool().heldBytes();
}

Grid<double> outputGrid(int width, int height, double fill) {
  const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  std::vector<double> values = outputValues(n);
  values.assign(n, fill);
  return Grid<double>::fromValues(width, height, std::move(values));
}

std::vector<double> outputValues(std::size_t n) {
  std::vector<double> values;
  values.reserve(n);  // allocated, not yet touched
  if (n * sizeof(double) >= 2 * kHugePage) {
    // madvise takes whole pages: the 2 MiB pages inside the buffer.
    const auto begin = reinterpret_cast<std::uintptr_t>(values.data());
    const std::uintptr_t first = (begin + kHugePage - 1) / kHugePage * kHugePage;
    const std::uintptr_t last = (begin + n * sizeof(double)) / kHugePage * kHugePage;
    if (last > first) adviseHuge(reinterpret_cast<void*>(first), last - first);
  }
  return values;
}

}  // namespace hbvp::detail
