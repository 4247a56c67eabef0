// Streamlines: gradient ascent on l = ln q (= descent on p), paper Sections II and IV-B.
// Step rule: RK2 midpoint on the unit direction of the bilinearly interpolated grad l, with a
// fixed step; every segment passes the conservative supercover test, and a step that would
// fail it is halved, then replaced by the discrete steepest-ascent move (docs/paths.md).
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "hbvp/error.hpp"
#include "hbvp/path.hpp"
#include "search/grid_moves.hpp"
#include "search/supercover.hpp"
#include "util/format.hpp"

namespace hbvp {
namespace {

std::string pointText(GridPoint p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%g, %g)", p.x, p.y);
  return buf;
}
std::string cellText(Cell c) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "(%d,%d)", c.x, c.y);
  return buf;
}

/// Reads l = ln q. Only traversable cells with finite l take part, so -inf neighbours never
/// enter a difference or an interpolation (no NaN).
class Sampler {
 public:
  Sampler(const Problem& pb, const Grid<double>& l) : pb_(pb), l_(l) {}

  bool usable(int x, int y) const {
    return detail::traversable(pb_, x, y) && std::isfinite(l_(x, y));
  }
  double l(int x, int y) const { return l_(x, y); }

  /// grad l at a usable cell centre: central difference where both neighbours are usable,
  /// one-sided where only one is, 0 where none is.
  Vec2 cellGradient(int x, int y) const { return {diff(x, y, 1, 0), diff(x, y, 0, 1)}; }

  /// Bilinear interpolation of the cell-centre gradients (or of l) over the usable cells among
  /// the four around p, weights renormalised. Returns false when none is usable.
  bool gradient(GridPoint p, Vec2& out) const {
    return interpolate(
        p,
        [&](int x, int y, double w, Vec2& acc) {
          const Vec2 g = cellGradient(x, y);
          acc.x += w * g.x;
          acc.y += w * g.y;
        },
        out);
  }
  bool value(GridPoint p, double& out) const {
    Vec2 acc;
    const bool ok = interpolate(
        p, [&](int x, int y, double w, Vec2& a) { a.x += w * l_(x, y); }, acc);
    out = acc.x;
    return ok;
  }

 private:
  double diff(int x, int y, int dx, int dy) const {
    const bool fwd = usable(x + dx, y + dy), bwd = usable(x - dx, y - dy);
    if (fwd && bwd) return 0.5 * (l_(x + dx, y + dy) - l_(x - dx, y - dy));
    if (fwd) return l_(x + dx, y + dy) - l_(x, y);
    if (bwd) return l_(x, y) - l_(x - dx, y - dy);
    return 0.0;
  }

  template <class F>
  bool interpolate(GridPoint p, F&& add, Vec2& out) const {
    const double fx0 = std::floor(p.x), fy0 = std::floor(p.y);
    const int x0 = static_cast<int>(fx0), y0 = static_cast<int>(fy0);
    const double tx = p.x - fx0, ty = p.y - fy0;
    const double wx[2] = {1.0 - tx, tx}, wy[2] = {1.0 - ty, ty};
    Vec2 acc;
    double wsum = 0.0;
    for (int j = 0; j < 2; ++j) {
      for (int i = 0; i < 2; ++i) {
        const double w = wx[i] * wy[j];
        if (w <= 0.0 || !usable(x0 + i, y0 + j)) continue;
        add(x0 + i, y0 + j, w, acc);
        wsum += w;
      }
    }
    if (wsum < 1e-12) {
      // p sits (almost) on unusable corners only: fall back to its own cell.
      const Cell c = cellOf(p);
      if (!usable(c.x, c.y)) return false;
      acc = {};
      add(c.x, c.y, 1.0, acc);
      wsum = 1.0;
    }
    out = {acc.x / wsum, acc.y / wsum};
    return true;
  }

  const Problem& pb_;
  const Grid<double>& l_;
};

class Tracer {
 public:
  Tracer(const Problem& pb, const Field& field, const StreamlineOptions& o)
      : pb_(pb), s_(pb, field.log_q), o_(o) {}

  /// Unit ascent direction at p, or false where the field is flat or unusable.
  bool direction(GridPoint p, Vec2& d) const {
    Vec2 g;
    if (!s_.gradient(p, g)) return false;
    // sqrt of the sum of squares, not std::hypot (3x slower here): |grad ln q| is far from
    // overflow or underflow (it is a difference of finite ln q values over one cell).
    const double n = std::sqrt(g.x * g.x + g.y * g.y);
    if (!(n > o_.flat_tolerance) || !std::isfinite(n)) return false;
    d = {g.x / n, g.y / n};
    return true;
  }

  /// One RK2 midpoint step of length h from p. False when the direction is undefined.
  bool rk2(GridPoint p, double h, GridPoint& q) const {
    Vec2 d1;
    if (!direction(p, d1)) return false;
    const GridPoint mid{p.x + 0.5 * h * d1.x, p.y + 0.5 * h * d1.y};
    Vec2 d2;
    if (!direction(mid, d2)) d2 = d1;
    q = {p.x + h * d2.x, p.y + h * d2.y};
    return true;
  }

  /// Whether the segment p-q is acceptable: it touches only traversable cells (supercover,
  /// so no blocked corner is cut) and q's cell has a finite ln q.
  bool acceptable(GridPoint p, GridPoint q) const {
    if (!detail::segmentFree(pb_, p, q)) return false;
    const Cell c = cellOf(q);
    return s_.usable(c.x, c.y);
  }

  /// Goal test: the nearest goal cell centre within goal_radius of p, if any.
  std::optional<GridPoint> nearGoal(GridPoint p) const {
    const double r = o_.goal_radius;
    const int x0 = static_cast<int>(std::ceil(p.x - r)), x1 = static_cast<int>(std::floor(p.x + r));
    const int y0 = static_cast<int>(std::ceil(p.y - r)), y1 = static_cast<int>(std::floor(p.y + r));
    std::optional<GridPoint> best;
    double best_d2 = r * r;
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        if (!pb_.nodes.contains(x, y) || pb_.nodes(x, y) != Node::Goal) continue;
        const double d2 = (p.x - x) * (p.x - x) + (p.y - y) * (p.y - y);
        if (d2 <= best_d2) {
          best_d2 = d2;
          best = GridPoint{static_cast<double>(x), static_cast<double>(y)};
        }
      }
    }
    return best;
  }

  /// Discrete steepest-ascent move from cell c: the legal 8-neighbour with the highest ln q
  /// strictly above l(c). False at a local maximum of ln q (local minimum of p).
  bool steepestNeighbour(Cell c, Cell& out) const {
    double best = s_.l(c.x, c.y);
    bool found = false;
    for (int k = 0; k < 8; ++k) {
      if (!detail::moveLegal(pb_, c.x, c.y, k)) continue;
      const int nx = c.x + detail::kMoveDx[k], ny = c.y + detail::kMoveDy[k];
      if (!s_.usable(nx, ny)) continue;
      if (s_.l(nx, ny) > best) {
        best = s_.l(nx, ny);
        out = {nx, ny};
        found = true;
      }
    }
    return found;
  }

  double progress(GridPoint p) const {
    double v = 0.0;
    if (s_.value(p, v)) return v;
    const Cell c = cellOf(p);
    return s_.l(c.x, c.y);
  }

  StreamlineResult run(GridPoint start) const {
    StreamlineResult r;
    r.points.reserve(256);
    r.points.push_back(start);
    GridPoint p = start;
    if (finishAtGoal(p, r)) return r;
    double best = progress(p);
    int since_best = 0;
    bool discrete_next = false;  // true right after a fallback move to a cell centre
    for (int step = 0; step < o_.max_steps; ++step) {
      GridPoint q;
      bool ok = false;
      double h = o_.step;
      for (int attempt = 0; attempt < 4 && !ok && !discrete_next; ++attempt, h *= 0.5) {
        if (!rk2(p, h, q)) break;
        ok = acceptable(p, q);
      }
      if (!ok) {
        // Fallback: one discrete steepest-ascent move, which strictly increases ln q and never
        // cuts a corner, straight from p where that segment is acceptable; else to the cell
        // centre first (a segment inside a free cell) and the move from there. Going to the
        // centre first put a kink in most paths through a 1-cell door: the step back to the
        // centre turns by more than 120 degrees (8room_000: 445 such turns on 60 paths).
        const Cell c = cellOf(p);
        const GridPoint cc = centre(c);
        Cell n;
        const bool at_centre = p.x == cc.x && p.y == cc.y;
        if (!at_centre && steepestNeighbour(c, n) && acceptable(p, centre(n))) {
          q = centre(n);
          discrete_next = false;
        } else if (!at_centre) {
          q = cc;
          discrete_next = true;
        } else {
          discrete_next = false;
          if (!steepestNeighbour(c, n)) {
            r.status = PathStatus::FlatField;
            r.reason = "no descent direction at " + pointText(p) + ": cell " + cellText(c) +
                       " is a local minimum of the potential (flat or trapped field)";
            return r;
          }
          q = centre(n);
        }
      }
      r.points.push_back(q);
      p = q;
      if (finishAtGoal(p, r)) return r;
      const double v = progress(p);
      if (v > best) {
        best = v;
        since_best = 0;
      } else if (++since_best >= o_.stall_window) {
        r.status = PathStatus::Oscillating;
        r.reason = "no progress in ln q for " + std::to_string(o_.stall_window) + " steps near " +
                   pointText(p);
        return r;
      }
    }
    r.status = PathStatus::StepLimit;
    r.reason = "max_steps = " + std::to_string(o_.max_steps) + " used up at " + pointText(p);
    return r;
  }

 private:
  /// Reached when within goal_radius of a goal centre; inside a goal cell but farther than
  /// goal_radius (goal_radius < 0.71), the path ends at that cell's centre.
  bool finishAtGoal(GridPoint p, StreamlineResult& r) const {
    if (const std::optional<GridPoint> g = nearGoal(p)) {
      // End on the goal cell centre when the last straight piece is legal, so path lengths
      // compare with cell-to-cell optimal lengths.
      if (!(*g == p) && detail::segmentFree(pb_, p, *g)) r.points.push_back(*g);
      r.status = PathStatus::Reached;
      return true;
    }
    const Cell c = cellOf(p);
    if (pb_.at(c) == Node::Goal) {
      r.points.push_back(centre(c));
      r.status = PathStatus::Reached;
      return true;
    }
    return false;
  }

  const Problem& pb_;
  Sampler s_;
  const StreamlineOptions& o_;
};

}  // namespace

std::string_view toString(PathStatus s) {
  switch (s) {
    case PathStatus::Reached:
      return "reached";
    case PathStatus::Unreachable:
      return "unreachable";
    case PathStatus::FlatField:
      return "flat-field";
    case PathStatus::Oscillating:
      return "oscillating";
    case PathStatus::StepLimit:
      return "step-limit";
  }
  return "?";
}

void StreamlineOptions::validate() const {
  if (!(step > 0.0 && step <= 1.0)) {
    throw InputError("streamline.step = " + detail::formatNumber(step) +
                     ": must lie in (0, 1] cells");
  }
  if (max_steps < 1 || max_steps > 100000000) {
    throw InputError("streamline.max_steps = " + std::to_string(max_steps) +
                     ": must lie in [1, 1e8]");
  }
  if (!(goal_radius > 0.0 && goal_radius <= 100.0)) {
    throw InputError("streamline.goal_radius = " + detail::formatNumber(goal_radius) +
                     ": must lie in (0, 100] cells");
  }
  if (!(flat_tolerance >= 0.0 && flat_tolerance < 1.0)) {
    throw InputError("streamline.flat_tolerance = " + detail::formatNumber(flat_tolerance) +
                     ": must lie in [0, 1)");
  }
  if (stall_window < 1) {
    throw InputError("streamline.stall_window = " + std::to_string(stall_window) +
                     ": must be at least 1");
  }
}

StreamlineResult traceStreamline(const Problem& problem, const Field& field, GridPoint start,
                                 const StreamlineOptions& options) {
  options.validate();
  if (field.width() != problem.width() || field.height() != problem.height()) {
    throw InputError("field is " + std::to_string(field.width()) + "x" +
                     std::to_string(field.height()) + " but the map is " +
                     std::to_string(problem.width()) + "x" + std::to_string(problem.height()));
  }
  if (!std::isfinite(start.x) || !std::isfinite(start.y)) {
    throw InputError("start " + pointText(start) + " is not a finite position");
  }
  const Cell c = cellOf(start);
  if (!problem.nodes.contains(c)) {
    throw InputError("start " + pointText(start) + " is outside the " +
                     std::to_string(problem.width()) + "x" + std::to_string(problem.height()) +
                     " map");
  }
  if (problem.nodes[c] == Node::Obstacle) {
    throw InputError("start " + pointText(start) + " is on an obstacle (cell " + cellText(c) + ")");
  }
  const double l0 = field.log_q[c];
  if (!(l0 > -std::numeric_limits<double>::infinity())) {  // -inf or NaN
    // A start cell with ln q = -inf next to a finite cell lies in an underflowed rim of the
    // field, not in a cut-off region: like checkValidity (-ln q = +inf descends to any finite
    // neighbour), step to the legal neighbour with the highest ln q and trace from there.
    Cell best{-1, -1};
    double lbest = -std::numeric_limits<double>::infinity();
    const unsigned legal = detail::legalMoves(problem, c.x, c.y);
    for (int k = 0; k < 8; ++k) {
      if (!(legal & (1u << k))) continue;
      const int nx = c.x + detail::kMoveDx[k], ny = c.y + detail::kMoveDy[k];
      if (field.log_q(nx, ny) > lbest) {
        lbest = field.log_q(nx, ny);
        best = {nx, ny};
      }
    }
    if (best.x < 0) {
      StreamlineResult r;
      r.points.push_back(start);
      r.status = PathStatus::Unreachable;
      r.reason = "start cell " + cellText(c) +
                 " is cut off from every goal (ln q = -inf there and at its neighbours)";
      return r;
    }
    StreamlineResult r = Tracer(problem, field, options).run(centre(best));
    std::vector<GridPoint> prefix{start};
    if (start != centre(c)) prefix.push_back(centre(c));
    r.points.insert(r.points.begin(), prefix.begin(), prefix.end());
    return r;
  }
  return Tracer(problem, field, options).run(start);
}

std::vector<Point> polylineToWorld(const MapGeometry& geometry, int map_height,
                                   std::span<const GridPoint> points) {
  std::vector<Point> out;
  out.reserve(points.size());
  for (const GridPoint& p : points) out.push_back(toWorld(geometry, map_height, p));
  return out;
}

}  // namespace hbvp
