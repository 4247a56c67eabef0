#pragma once
// Internal: flat, reusable scratch arrays and a binary heap for A* and Dijkstra. One workspace
// per thread is kept between calls; a generation stamp marks which entries belong to the
// current search, so a query costs O(nodes touched), not O(cells).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace hbvp::detail {

struct HeapEntry {
  double f;           // priority: g + h
  double g;           // cost so far (tie-break: larger g first, i.e. deeper nodes)
  std::int32_t cell;  // flat index
};

/// std::push_heap builds a max-heap: "a < b" must mean "a is popped after b".
struct HeapAfter {
  bool operator()(const HeapEntry& a, const HeapEntry& b) const {
    if (a.f != b.f) return a.f > b.f;
    return a.g < b.g;
  }
};

class SearchWorkspace {
 public:
  /// Prepares for a new search over `cells` cells (allocates only when the size grows).
  void begin(std::size_t cells) {
    if (stamp_.size() < cells) {
      stamp_.assign(cells, 0);
      closed_.assign(cells, 0);
      g_.resize(cells);
      parent_.resize(cells);
      generation_ = 0;
    }
    if (++generation_ == 0) {  // wrapped: clear once every 2^32 searches
      std::fill(stamp_.begin(), stamp_.end(), 0u);
      std::fill(closed_.begin(), closed_.end(), 0u);
      generation_ = 1;
    }
    heap_.clear();
  }
  bool seen(std::size_t i) const { return stamp_[i] == generation_; }
  bool closed(std::size_t i) const { return closed_[i] == generation_; }
  void close(std::size_t i) { closed_[i] = generation_; }
  double g(std::size_t i) const { return seen(i) ? g_[i] : kInf; }
  std::int32_t parent(std::size_t i) const { return parent_[i]; }
  void set(std::size_t i, double g, std::int32_t parent) {
    stamp_[i] = generation_;
    g_[i] = g;
    parent_[i] = parent;
  }
  void push(HeapEntry e) {
    heap_.push_back(e);
    std::push_heap(heap_.begin(), heap_.end(), HeapAfter{});
  }
  bool empty() const { return heap_.empty(); }
  HeapEntry pop() {
    std::pop_heap(heap_.begin(), heap_.end(), HeapAfter{});
    const HeapEntry e = heap_.back();
    heap_.pop_back();
    return e;
  }
  void reserveHeap(std::size_t n) { heap_.reserve(n); }

  static constexpr double kInf = 1e300;

 private:
  std::vector<std::uint32_t> stamp_;
  std::vector<std::uint32_t> closed_;
  std::vector<double> g_;
  std::vector<std::int32_t> parent_;
  std::vector<HeapEntry> heap_;
  std::uint32_t generation_ = 0;
};

/// The calling thread's workspace.
SearchWorkspace& threadWorkspace();

}  // namespace hbvp::detail
