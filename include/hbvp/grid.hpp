#pragma once
// Grid<T>: a dense, row-major 2-D array that is a plain value type (copyable, comparable).
// Index (x, y) = (column, row); row 0 is the map file's first row.
#include <cassert>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "hbvp/error.hpp"
#include "hbvp/geometry.hpp"

namespace hbvp {

/// Largest map the library accepts, in cells. Readers reject larger headers before allocating.
/// (8192 x 8192; a solve needs on the order of 100 bytes per cell.)
inline constexpr std::int64_t kMaxCells = std::int64_t{1} << 26;

template <class T>
class Grid {
 public:
  using value_type = T;

  Grid() = default;
  Grid(int width, int height, const T& fill = T{})
      : width_(width), height_(height), data_(static_cast<std::size_t>(width) * height, fill) {
    assert(width >= 0 && height >= 0);
  }

  /// A grid that adopts `values`, row-major, width * height of them (a buffer filled
  /// elsewhere: no copy). Throws InputError when the count differs.
  static Grid fromValues(int width, int height, std::vector<T> values) {
    if (width < 0 || height < 0 ||
        values.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) {
      throw InputError("Grid::fromValues: " + std::to_string(values.size()) + " values for a " +
                       std::to_string(width) + " x " + std::to_string(height) + " grid");
    }
    Grid g;
    g.width_ = width;
    g.height_ = height;
    g.data_ = std::move(values);
    return g;
  }

  int width() const { return width_; }
  int height() const { return height_; }
  std::size_t size() const { return data_.size(); }
  bool empty() const { return data_.empty(); }

  bool contains(int x, int y) const { return x >= 0 && y >= 0 && x < width_ && y < height_; }
  bool contains(Cell c) const { return contains(c.x, c.y); }
  std::size_t index(int x, int y) const {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
           static_cast<std::size_t>(x);
  }
  std::size_t index(Cell c) const { return index(c.x, c.y); }
  Cell cellAt(std::size_t i) const {
    return {static_cast<int>(i % static_cast<std::size_t>(width_)),
            static_cast<int>(i / static_cast<std::size_t>(width_))};
  }

  T& operator()(int x, int y) { return data_[index(x, y)]; }
  const T& operator()(int x, int y) const { return data_[index(x, y)]; }
  T& operator[](Cell c) { return data_[index(c)]; }
  const T& operator[](Cell c) const { return data_[index(c)]; }

  T* data() { return data_.data(); }
  const T* data() const { return data_.data(); }
  std::vector<T>& values() { return data_; }
  const std::vector<T>& values() const { return data_; }

  void fill(const T& v) { data_.assign(data_.size(), v); }

  friend bool operator==(const Grid&, const Grid&) = default;

 private:
  int width_ = 0;
  int height_ = 0;
  std::vector<T> data_;
};

}  // namespace hbvp
