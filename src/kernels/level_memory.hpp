#pragma once
// Memory for the arrays of the multigrid levels: std::vector with an allocator that asks the
// kernel for transparent huge pages (2 MiB).
//
// Why: a fresh solve first-touches every array of every level, and with 4 KiB pages that is
// one page fault per 4 KiB. Measured on the 2-core VM of docs/benchmarks.md, faults and the
// kernel's zeroing were 60% of a fresh 513^2 Galerkin solve (perf), and running the same binary
// with glibc's huge-page tunable (GLIBC_TUNABLES=glibc.malloc.hugetlb=1) took it from 133 to
// 32 ms. The allocator does the same for these arrays only, without the tunable:
// - arrays of 2 MiB and more get their own 2 MiB-aligned block of whole huge pages, all
//   advised (a tail under 64 KiB in the last one stays in small pages);
// - arrays from 16 KiB up to 2 MiB are carved from shared 2 MiB slabs, each one huge page;
//   a slab goes back to the heap once all its arrays are freed (the one being carved is
//   reused instead). A first `hbvp plan` on umass spent 70-90 ms of its solve's setup in
//   small-page faults, 18-31 ms with slabs;
// - smaller arrays come from the heap.
// The pool keeps no memory for later solves: what solves reuse is kept by its owner, a Solver's
// workspace (its levels) or, for hbvp::solve(), one workspace per thread (solver/solver.cpp),
// and destroying the owner gives it back.
// Where the kernel has no transparent huge pages (or another OS), the advice is ignored and
// the arrays are ordinary memory. Under AddressSanitizer every array is its own allocation.
#include <algorithm>
#include <cstddef>
#include <limits>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

#include "hbvp/grid.hpp"

namespace hbvp::detail {

/// A grid for a solve's output (the Field every solve returns), filled with `fill`. Its
/// memory is the caller's to keep, so it is a plain std::vector; but the kernel is advised to
/// back its whole 2 MiB pages with huge pages before the fill first-touches them. Measured on
/// the development VM: the 7.4 MB field of epic/large_maze took 24 ms to create in a fresh
/// process (small-page faults), 3 ms in memory touched before.
Grid<double> outputGrid(int width, int height, double fill);
/// The same memory, reserved for n values and advised but empty: for a caller that appends
/// every value (toField), so that no fill is written only to be overwritten.
std::vector<double> outputValues(std::size_t n);

/// `bytes` of memory, 64-byte aligned from 16 KiB, as above. Thread-safe. Throws std::bad_alloc.
void* allocateLevelMemory(std::size_t bytes);
void freeLevelMemory(void* p, std::size_t bytes) noexcept;
/// The bytes of the slabs allocated and not yet given back: those of live arrays, and at most
/// one slab more (the one being carved). 0 under AddressSanitizer, which has no slabs.
std::size_t slabBytesHeld();

template <class T>
struct LevelAllocator {
  using value_type = T;
  LevelAllocator() = default;
  template <class U>
  LevelAllocator(const LevelAllocator<U>&) noexcept {}  // NOLINT: implicit, as std requires
  T* allocate(std::size_t n) { return static_cast<T*>(allocateLevelMemory(n * sizeof(T))); }
  void deallocate(T* p, std::size_t n) noexcept { freeLevelMemory(p, n * sizeof(T)); }
  friend bool operator==(const LevelAllocator&, const LevelAllocator&) { return true; }
};

/// A level array (QLevel, GalerkinLevel).
template <class T>
using LevelArray = std::vector<T, LevelAllocator<T>>;

/// The same memory, but resize() leaves new elements of a trivial type uninitialised: for a
/// large array that is written in full before it is read (the layer solver's factor pool,
/// 110 MB on epic/large_maze, whose zero-fill alone was 5% of the solve; the arrays of the
/// Galerkin levels; u, r, prev and mask of a QLevel). In the sanitizer build (HBVP_SANITIZE)
/// new floating-point elements are NaN instead.
template <class T>
struct UninitialisedLevelAllocator : LevelAllocator<T> {
  template <class U>
  struct rebind {
    using other = UninitialisedLevelAllocator<U>;
  };
  UninitialisedLevelAllocator() = default;
  template <class U>
  UninitialisedLevelAllocator(const UninitialisedLevelAllocator<U>&) noexcept {}  // NOLINT
  template <class U>
  void construct(U* p) noexcept {
#ifdef HBVP_POISON_UNINITIALISED
    // The sanitizer build: a NaN, so that a read before the write the caller promises spreads
    // into the results and the tests fail (fresh memory is zero, which would hide it).
    if constexpr (std::is_floating_point_v<U>) {
      ::new (static_cast<void*>(p)) U(std::numeric_limits<U>::quiet_NaN());
      return;
    }
#endif
    ::new (static_cast<void*>(p)) U;  // default-initialised: no zeroing for trivial types
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};
template <class T>
using UninitialisedLevelArray = std::vector<T, UninitialisedLevelAllocator<T>>;

/// Sizes v to `planes` planes of a padded grid (`stride` x `rows` nodes each) and zeroes each
/// plane's ghost ring (first and last row and column), for an array whose interior the caller
/// writes in full before it reads it: nodes beyond the old size stay uninitialised, those
/// within keep their values. A zero fill of every node only to overwrite it was 5-7% of a
/// fresh 513^2 solve.
template <class T>
void sizeWithZeroGhosts(UninitialisedLevelArray<T>& v, std::size_t stride, std::size_t rows,
                        int planes = 1) {
  const std::size_t n = stride * rows;
  v.resize(static_cast<std::size_t>(planes) * n);
  if (n == 0) return;
  for (int k = 0; k < planes; ++k) {
    T* p = v.data() + static_cast<std::size_t>(k) * n;
    std::fill(p, p + stride, T{});
    std::fill(p + n - stride, p + n, T{});
    for (std::size_t row = stride; row < n - stride; row += stride) {
      p[row] = T{};
      p[row + stride - 1] = T{};
    }
  }
}
/// The same for the padded grid of a level (QLevel, GalerkinLevel: `stride` x `h + 2`).
template <class T, class Level>
void sizeWithZeroGhosts(UninitialisedLevelArray<T>& v, const Level& L, int planes = 1) {
  sizeWithZeroGhosts(v, static_cast<std::size_t>(L.stride), static_cast<std::size_t>(L.h) + 2,
                     planes);
}

}  // namespace hbvp::detail
