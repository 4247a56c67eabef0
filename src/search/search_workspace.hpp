#pragma once
// Internal: flat, reusable scratch arrays and a binary heap for A* and Dijkstra. One workspace
// per thread is kept between calls; a generation stamp marks which entries belong to the
// current search, so a query costs O(nodes touched), not O(cells).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace hbvp::detail {

/// 16 bytes. Only f decides optimality; g is kept in float for the tie-break alone (the exact g
/// lives in the workspace), so a rounding there can change which of two equal-f nodes pops
/// first, never the result.
struct HeapEntry {
  double f;           // priority: g + h
  float g;            // tie-break: larger g first (deeper nodes)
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
    if (state_.size() < cells) {
      state_.assign(cells, NodeState{});
      generation_ = 0;
    }
    if (++generation_ >= kMaxGeneration) {  // wrapped: clear once every 2^31 searches
      std::fill(state_.begin(), state_.end(), NodeState{});
      generation_ = 1;
    }
    heap_.clear();
  }
  // One 16-byte record per cell, so a visit touches one cache line. stamp = 2 * generation:
  // seen in this search; 2 * generation + 1: closed.
  bool seen(std::size_t i) const { return (state_[i].stamp >> 1) == generation_; }
  bool closed(std::size_t i) const { return state_[i].stamp == 2 * generation_ + 1; }
  void close(std::size_t i) { state_[i].stamp = 2 * generation_ + 1; }
  double g(std::size_t i) const { return seen(i) ? state_[i].g : kInf; }
  std::int32_t parent(std::size_t i) const { return state_[i].parent; }
  void set(std::size_t i, double g, std::int32_t parent) {
    state_[i] = {2 * generation_, parent, g};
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

  static constexpr double kInf = 1e300;

 private:
  struct NodeState {
    std::uint32_t stamp = 0;
    std::int32_t parent = -1;
    double g = 0.0;
  };
  static constexpr std::uint32_t kMaxGeneration = 0x7fffffffu;
  std::vector<NodeState> state_;
  std::vector<HeapEntry> heap_;
  std::uint32_t generation_ = 0;
};

/// The calling thread's workspace.
SearchWorkspace& threadWorkspace();

}  // namespace hbvp::detail
