#pragma once
// Result writers. Each writes to a temporary file beside the target and renames it into
// place, so a failure never leaves a half-written file. Errors throw hbvp::Error.
#include <filesystem>
#include <optional>
#include <span>
#include <vector>

#include "hbvp/field.hpp"
#include "hbvp/geometry.hpp"
#include "hbvp/grid.hpp"
#include "hbvp/occupancy_map.hpp"
#include "hbvp/problem.hpp"

namespace hbvp::io {

/// float64 .npy, shape (height, width), C order, row 0 = the map file's first row.
void writeNpy(const std::filesystem::path& file, const Grid<double>& values);
/// Reads a float64 2-D .npy written by writeNpy (used by tests and tools).
Grid<double> readNpy(const std::filesystem::path& file);

struct RenderPath {
  std::vector<GridPoint> points;  // cells
  std::uint32_t rgb = 0xffffff;   // colour, 0xRRGGBB
};

/// The colour `hbvp plan --png` draws its i-th path in (red, white, green, orange, cyan, then
/// again), so that every layer draws the same picture.
std::uint32_t pathColour(std::size_t i);

struct RenderOptions {
  int scale = 0;           // pixels per cell; 0 = choose so the longer side is ~1024 px
  bool arrows = false;     // draw descent arrows on a coarse lattice
  int arrow_spacing = 16;  // cells between arrows
  /// Throws InputError unless scale is in [0, 64] and arrow_spacing in [2, 4096].
  void validate() const;
};

/// PNG of the potential: a colour map of ln q (q = 1 - p, i.e. log scale; viridis-like,
/// bright near the goals), obstacles near-black, goals magenta, free cells cut off from every
/// goal (ln q = -inf) dark grey, paths drawn as anti-aliased polylines, optional arrows
/// pointing downhill in p (uphill in ln q). Throws InputError when the field does not match
/// the problem or the image would exceed 2^26 pixels, hbvp::Error when writing fails.
void writeFieldPng(const std::filesystem::path& file, const Problem& problem, const Field& field,
                   std::span<const RenderPath> paths, const RenderOptions& options = {});
/// Same, and cells that are Unknown in `map` are drawn mid-grey.
void writeFieldPng(const std::filesystem::path& file, const OccupancyMap& map,
                   const Problem& problem, const Field& field, std::span<const RenderPath> paths,
                   const RenderOptions& options = {});
/// The pixel scale writeFieldPng uses for a width x height map with these options.
int renderScale(int width, int height, const RenderOptions& options = {});

/// Paths as CSV: path,index,x,y[,wx,wy] (cells, and metres where geometry is known).
void writePathsCsv(const std::filesystem::path& file, std::span<const std::vector<GridPoint>> paths,
                   const std::optional<MapGeometry>& geometry, int map_height);

}  // namespace hbvp::io
