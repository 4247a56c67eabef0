// PNG rendering of a solved field: ln q as a colour map (ln q is the log of q = 1 - p, so a
// linear colour scale in ln q is the log scale the potential needs), map cells, paths, arrows.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "hbvp/error.hpp"
#include "hbvp/io/writers.hpp"
#include "io/atomic_file.hpp"
#include "io/png_encoder.hpp"

namespace hbvp::io {
namespace {

struct Rgb {
  float r, g, b;
};

// Perceptually ordered colour ramp (dark violet -> blue -> green -> yellow), sampled at nine
// evenly spaced stops in the manner of viridis; intermediate values are interpolated.
constexpr std::array<Rgb, 9> kRamp = {{{68, 1, 84},
                                       {72, 40, 120},
                                       {62, 73, 137},
                                       {49, 104, 142},
                                       {38, 130, 142},
                                       {31, 158, 137},
                                       {53, 183, 121},
                                       {110, 206, 88},
                                       {253, 231, 37}}};

constexpr Rgb kObstacle{18, 18, 22};
constexpr Rgb kUnknown{128, 128, 128};
constexpr Rgb kCutOff{60, 60, 60};
constexpr Rgb kGoal{255, 0, 255};
constexpr Rgb kArrow{255, 255, 255};
constexpr int kContourBands = 12;          // iso-lines of ln q, to show the shape of the field
constexpr std::size_t kMaxGoalRings = 64;  // ring markers around goals when there are few
constexpr std::int64_t kMaxPixels = std::int64_t{1} << 26;

Rgb ramp(double t) {
  t = std::clamp(t, 0.0, 1.0) * (kRamp.size() - 1);
  const std::size_t i = std::min(static_cast<std::size_t>(t), kRamp.size() - 2);
  const float f = static_cast<float>(t - static_cast<double>(i));
  const Rgb a = kRamp[i], b = kRamp[i + 1];
  return {a.r + f * (b.r - a.r), a.g + f * (b.g - a.g), a.b + f * (b.b - a.b)};
}

Rgb fromHex(std::uint32_t rgb) {
  return {static_cast<float>((rgb >> 16) & 0xff), static_cast<float>((rgb >> 8) & 0xff),
          static_cast<float>(rgb & 0xff)};
}

class Canvas {
 public:
  Canvas(int w, int h)
      : w_(w),
        h_(h),
        px_(static_cast<std::size_t>(w) * h * 3, 0),
        cover_(static_cast<std::size_t>(w) * h, 0.0f) {}
  int width() const { return w_; }
  int height() const { return h_; }

  void fillRect(int x0, int y0, int s, Rgb c) {
    for (int y = y0; y < y0 + s; ++y)
      for (int x = x0; x < x0 + s; ++x) set(x, y, c);
  }
  void set(int x, int y, Rgb c) {
    std::uint8_t* p = &px_[(static_cast<std::size_t>(y) * w_ + x) * 3];
    p[0] = static_cast<std::uint8_t>(std::lround(std::clamp(c.r, 0.0f, 255.0f)));
    p[1] = static_cast<std::uint8_t>(std::lround(std::clamp(c.g, 0.0f, 255.0f)));
    p[2] = static_cast<std::uint8_t>(std::lround(std::clamp(c.b, 0.0f, 255.0f)));
  }

  /// Anti-aliased stroke: records coverage (max over segments, so joints do not darken);
  /// `flush` blends it in one colour.
  void stroke(double ax, double ay, double bx, double by, double half_width) {
    const double pad = half_width + 1.0;
    // Clamp in floating point first: far-off points must not overflow the int conversion.
    auto clampTo = [](double v, int hi) {
      return static_cast<int>(std::clamp(v, -1.0, static_cast<double>(hi)));
    };
    const int x0 = std::max(0, clampTo(std::floor(std::min(ax, bx) - pad), w_));
    const int x1 = std::min(w_ - 1, clampTo(std::ceil(std::max(ax, bx) + pad), w_));
    const int y0 = std::max(0, clampTo(std::floor(std::min(ay, by) - pad), h_));
    const int y1 = std::min(h_ - 1, clampTo(std::ceil(std::max(ay, by) + pad), h_));
    if (x0 > x1 || y0 > y1) return;
    const double dx = bx - ax, dy = by - ay, len2 = dx * dx + dy * dy;
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const double px = x + 0.5 - ax, py = y + 0.5 - ay;  // pixel centre
        const double t = len2 > 0.0 ? std::clamp((px * dx + py * dy) / len2, 0.0, 1.0) : 0.0;
        const double d = std::hypot(px - t * dx, py - t * dy);
        const float a = static_cast<float>(std::clamp(half_width + 0.5 - d, 0.0, 1.0));
        float& c = cover_[static_cast<std::size_t>(y) * w_ + x];
        c = std::max(c, a);
      }
    }
    bx0_ = std::min(bx0_, x0), bx1_ = std::max(bx1_, x1);
    by0_ = std::min(by0_, y0), by1_ = std::max(by1_, y1);
  }
  void flush(Rgb colour) {
    for (int y = by0_; y <= by1_; ++y) {
      for (int x = bx0_; x <= bx1_; ++x) {
        float& a = cover_[static_cast<std::size_t>(y) * w_ + x];
        if (a <= 0.0f) continue;
        std::uint8_t* p = &px_[(static_cast<std::size_t>(y) * w_ + x) * 3];
        set(x, y,
            {p[0] + a * (colour.r - p[0]), p[1] + a * (colour.g - p[1]),
             p[2] + a * (colour.b - p[2])});
        a = 0.0f;
      }
    }
    bx0_ = by0_ = std::numeric_limits<int>::max();
    bx1_ = by1_ = -1;
  }
  const std::vector<std::uint8_t>& pixels() const { return px_; }

 private:
  int w_, h_;
  std::vector<std::uint8_t> px_;
  std::vector<float> cover_;
  int bx0_ = std::numeric_limits<int>::max(), bx1_ = -1;
  int by0_ = std::numeric_limits<int>::max(), by1_ = -1;
};

/// Direction of steepest ascent of ln q at a free cell (towards the goals), by central
/// differences where both neighbours are finite, one-sided otherwise. {0,0} if flat.
Vec2 ascent(const Field& field, int x, int y) {
  auto value = [&](int cx, int cy) {
    return field.log_q.contains(cx, cy) ? field.log_q(cx, cy)
                                        : -std::numeric_limits<double>::infinity();
  };
  const double c = value(x, y);
  auto diff = [&](double minus, double plus) {
    const bool fm = std::isfinite(minus), fp = std::isfinite(plus);
    if (fm && fp) return (plus - minus) / 2.0;
    if (fp) return plus - c;
    if (fm) return c - minus;
    return 0.0;
  };
  const Vec2 g{diff(value(x - 1, y), value(x + 1, y)), diff(value(x, y - 1), value(x, y + 1))};
  const double n = norm(g);
  return n > 0.0 && std::isfinite(n) ? Vec2{g.x / n, g.y / n} : Vec2{};
}

}  // namespace

std::uint32_t pathColour(std::size_t i) {
  constexpr std::uint32_t kColours[] = {0xff3030, 0xffffff, 0x30ff30, 0xffa000, 0x00e0ff};
  return kColours[i % std::size(kColours)];
}

namespace {

void render(const std::filesystem::path& file, const OccupancyMap* map, const Problem& problem,
            const Field& field, std::span<const RenderPath> paths, const RenderOptions& options) {
  options.validate();
  const int w = problem.width(), h = problem.height();
  if (field.width() != w || field.height() != h)
    throw InputError("field is " + std::to_string(field.width()) + " x " +
                     std::to_string(field.height()) + " but the problem is " + std::to_string(w) +
                     " x " + std::to_string(h));
  if (map && (map->width() != w || map->height() != h))
    throw InputError("map is " + std::to_string(map->width()) + " x " +
                     std::to_string(map->height()) + " but the problem is " + std::to_string(w) +
                     " x " + std::to_string(h));
  if (w <= 0 || h <= 0) throw InputError("cannot render an empty map");
  const int s = renderScale(w, h, options);
  if (std::int64_t{w} * s * std::int64_t{h} * s > kMaxPixels)
    throw InputError("rendering " + std::to_string(w) + " x " + std::to_string(h) +
                     " cells at scale " + std::to_string(s) + " exceeds " +
                     std::to_string(kMaxPixels) + " pixels");

  // Colour scale: ln q from its lowest finite value on a free cell (t = 0) up to 0 (goal).
  double lo = 0.0;
  for (std::size_t i = 0; i < problem.nodes.size(); ++i) {
    const double v = field.log_q.values()[i];
    if (problem.nodes.values()[i] == Node::Free && std::isfinite(v)) lo = std::min(lo, v);
  }
  auto scaled = [&](double v) { return lo < 0.0 ? std::clamp(1.0 - v / lo, 0.0, 1.0) : 1.0; };
  auto band = [&](int x, int y) {
    const double v = field.log_q(x, y);
    if (problem.nodes(x, y) != Node::Free || !std::isfinite(v)) return -1;
    return std::min(kContourBands - 1, static_cast<int>(scaled(v) * kContourBands));
  };

  Canvas canvas(w * s, h * s);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      Rgb c;
      const Node n = problem.nodes(x, y);
      const double v = field.log_q(x, y);
      if (map && map->cells(x, y) == Occupancy::Unknown && n != Node::Goal) {
        c = kUnknown;
      } else if (n == Node::Obstacle) {
        c = kObstacle;
      } else if (n == Node::Goal) {
        c = kGoal;
      } else if (!std::isfinite(v)) {
        c = kCutOff;
      } else {
        c = ramp(scaled(v));
        // Darken the cell on the low side of a band edge: thin iso-lines of ln q.
        const int b = band(x, y);
        const bool edge = (x + 1 < w && band(x + 1, y) > b) || (x > 0 && band(x - 1, y) > b) ||
                          (y + 1 < h && band(x, y + 1) > b) || (y > 0 && band(x, y - 1) > b);
        if (edge && s >= 2) c = {c.r * 0.8f, c.g * 0.8f, c.b * 0.8f};
      }
      canvas.fillRect(x * s, y * s, s, c);
    }
  }

  // Cell (x, y) has its centre at pixel ((x + 0.5) s, (y + 0.5) s).
  auto px = [s](double cell) { return (cell + 0.5) * s; };
  if (options.arrows) {
    const int sp = options.arrow_spacing;
    const double len = 0.35 * sp * s, head = std::max(3.0, 0.4 * len);
    for (int y = sp / 2; y < h; y += sp) {
      for (int x = sp / 2; x < w; x += sp) {
        if (problem.nodes(x, y) != Node::Free || !std::isfinite(field.log_q(x, y))) continue;
        const Vec2 d = ascent(field, x, y);
        if (d.x == 0.0 && d.y == 0.0) continue;
        const double cx = px(x), cy = px(y);
        const double tx = cx + d.x * len, ty = cy + d.y * len;  // tip
        canvas.stroke(cx - d.x * len, cy - d.y * len, tx, ty, 0.5);
        // Head: two strokes at +-30 degrees back from the tip.
        for (double sign : {-1.0, 1.0}) {
          const double c30 = 0.8660254037844386, s30 = 0.5 * sign;
          const double hx = -(d.x * c30 - d.y * s30), hy = -(d.x * s30 + d.y * c30);
          canvas.stroke(tx, ty, tx + hx * head, ty + hy * head, 0.7);
        }
      }
    }
    canvas.flush(kArrow);
  }
  // Few goal cells are hard to see at one cell each: ring them.
  std::vector<Cell> goals;
  for (std::size_t i = 0; i < problem.nodes.size() && goals.size() <= kMaxGoalRings; ++i)
    if (problem.nodes.values()[i] == Node::Goal) goals.push_back(problem.nodes.cellAt(i));
  if (goals.size() <= kMaxGoalRings) {
    const double r = std::max(6.0, 2.5 * s);
    constexpr int kSides = 24;
    for (Cell g : goals) {
      for (int k = 0; k < kSides; ++k) {
        const double a0 = 2.0 * std::numbers::pi * k / kSides,
                     a1 = 2.0 * std::numbers::pi * (k + 1) / kSides;
        canvas.stroke(px(g.x) + r * std::cos(a0), px(g.y) + r * std::sin(a0),
                      px(g.x) + r * std::cos(a1), px(g.y) + r * std::sin(a1), 1.0);
      }
    }
    canvas.flush(kGoal);
  }

  const double half = std::max(1.0, 0.3 * s);
  for (const RenderPath& path : paths) {
    for (std::size_t i = 0; i + 1 < path.points.size(); ++i) {
      const GridPoint a = path.points[i], b = path.points[i + 1];
      if (!std::isfinite(a.x + a.y + b.x + b.y)) continue;
      canvas.stroke(px(a.x), px(a.y), px(b.x), px(b.y), half);
    }
    // A dot marks the start.
    if (!path.points.empty() && std::isfinite(path.points[0].x + path.points[0].y))
      canvas.stroke(px(path.points[0].x), px(path.points[0].y), px(path.points[0].x),
                    px(path.points[0].y), half * 2.5);
    canvas.flush(fromHex(path.rgb));
  }
  detail::writeFileAtomic(file,
                          detail::encodeRgbPng(canvas.pixels(), canvas.width(), canvas.height()));
}

}  // namespace

void RenderOptions::validate() const {
  if (scale < 0 || scale > 64)
    throw InputError("scale = " + std::to_string(scale) +
                     ": must lie in [0, 64] pixels per cell (0 = automatic)");
  if (arrow_spacing < 2 || arrow_spacing > 4096)
    throw InputError("arrow_spacing = " + std::to_string(arrow_spacing) +
                     ": must lie in [2, 4096] cells");
}

int renderScale(int width, int height, const RenderOptions& options) {
  if (options.scale > 0) return options.scale;
  const int side = std::max({width, height, 1});
  return std::max(1, static_cast<int>(std::lround(1024.0 / side)));
}

void writeFieldPng(const std::filesystem::path& file, const Problem& problem, const Field& field,
                   std::span<const RenderPath> paths, const RenderOptions& options) {
  render(file, nullptr, problem, field, paths, options);
}

void writeFieldPng(const std::filesystem::path& file, const OccupancyMap& map,
                   const Problem& problem, const Field& field, std::span<const RenderPath> paths,
                   const RenderOptions& options) {
  render(file, &map, problem, field, paths, options);
}

}  // namespace hbvp::io
