// Anytime coarse-to-fine planning: the pyramid of conservative coarse problems, solved
// coarsest first (Algorithm 1, lines 3 and 14: "set M_i as the finer grid ready to use"), and
// the stitched path of a robot that follows the finest ready level (Fig. 4).
#include "hbvp/anytime.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "hbvp/costs.hpp"
#include "hbvp/error.hpp"
#include "util/format.hpp"

namespace hbvp {
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

bool hasGoal(const Problem& p) {
  return std::any_of(p.nodes.values().begin(), p.nodes.values().end(),
                     [](Node n) { return n == Node::Goal; });
}

/// Whether a robot at fine position p can follow level L's field there: its level cell is
/// free (not a coarse goal block, where the coarse field cannot be trusted near fine walls)
/// and connected to a goal.
bool usable(const LevelField& L, GridPoint p) {
  const Cell c = cellOf(toLevel(p, L.scale));
  if (!L.problem.nodes.contains(c)) return false;
  const Node n = L.problem.nodes[c];
  if (n == Node::Obstacle) return false;
  if (n == Node::Goal) return L.level == 0;
  return std::isfinite(L.field.log_q[c]);
}

}  // namespace

void AnytimeOptions::validate() const {
  if (levels < 0 || levels > 16) {
    throw InputError("anytime.levels = " + std::to_string(levels) +
                     ": must lie in [0, 16] (0 = automatic)");
  }
  if (min_side < 2) {
    throw InputError("anytime.min_side = " + std::to_string(min_side) + ": must be >= 2");
  }
  solver.validate();
}

void StitchOptions::validate() const {
  if (!(speed > 0.0) || !std::isfinite(speed)) {
    throw InputError("stitch.speed = " + detail::formatNumber(speed) +
                     ": must be a finite number of cells per ms > 0");
  }
  streamline.validate();
}

Problem coarsenProblem(const Problem& fine, int f) {
  if (f < 1) throw InputError("coarsen factor = " + std::to_string(f) + ": must be >= 1");
  if (f == 1) return fine;
  const int w = (fine.width() + f - 1) / f, h = (fine.height() + f - 1) / f;
  Problem c;
  c.epsilon = fine.epsilon;
  c.direction = fine.direction;
  c.nodes = Grid<Node>(w, h, Node::Free);
  const bool dirs = !fine.direction_field.empty();
  if (dirs) c.direction_field = Grid<Vec2>(w, h);
  if (fine.weighted()) {
    // A block costs what its dearest cell does, and W grows with the cell's side, as the decay
    // of ln q per cell does (Problem::costs), up to the largest weight allowed.
    c.costs = Grid<std::uint8_t>(w, h, 0);
    c.cost_weight = std::min(fine.cost_weight * f, kMaxCostWeight);
  }
  for (int Y = 0; Y < h; ++Y) {
    for (int X = 0; X < w; ++X) {
      bool blocked = false, goal = false;
      for (int y = f * Y; y < f * Y + f && !blocked; ++y) {
        for (int x = f * X; x < f * X + f; ++x) {
          const Node n = fine.at({x, y});  // outside the map: obstacle
          blocked = blocked || n == Node::Obstacle;
          goal = goal || n == Node::Goal;
          if (fine.weighted() && fine.nodes.contains(x, y)) {
            c.costs(X, Y) = std::max(c.costs(X, Y), fine.costs(x, y));
          }
        }
      }
      c.nodes(X, Y) = blocked ? Node::Obstacle : goal ? Node::Goal : Node::Free;
      if (dirs) c.direction_field(X, Y) = fine.direction_field(f * X, f * Y);
    }
  }
  // Obstacle wins over goal; if that removed every goal, keep the goal blocks instead (their
  // fine obstacles are then not represented, and stitchPath never follows a coarse field
  // inside a goal block).
  if (!hasGoal(c) && hasGoal(fine)) {
    for (int y = 0; y < fine.height(); ++y) {
      for (int x = 0; x < fine.width(); ++x) {
        if (fine.nodes(x, y) == Node::Goal) c.nodes(x / f, y / f) = Node::Goal;
      }
    }
  }
  return c;
}

GridPoint toLevel(GridPoint p, int scale) {
  const double off = 0.5 * (scale - 1);
  return {(p.x - off) / scale, (p.y - off) / scale};
}

GridPoint fromLevel(GridPoint p, int scale) {
  const double off = 0.5 * (scale - 1);
  return {p.x * scale + off, p.y * scale + off};
}

std::vector<LevelField> solveAnytime(const Problem& fine, const AnytimeOptions& options,
                                     const LevelObserver& observer) {
  options.validate();
  fine.validate();
  const auto t0 = Clock::now();
  int count = options.levels;
  if (count == 0) {
    count = 1;
    for (int s = std::min(fine.width(), fine.height()); s / 2 > options.min_side; s /= 2) ++count;
  }
  std::vector<LevelField> out;
  for (int k = count - 1; k >= 0; --k) {
    LevelField L;
    L.level = k;
    L.scale = 1 << k;
    L.problem = coarsenProblem(fine, L.scale);
    if (k > 0 && !hasGoal(L.problem)) continue;
    Solution s = solve(L.problem, options.solver);
    L.field = std::move(s.field);
    L.report = std::move(s.report);
    L.ready_ms = msSince(t0);
    out.push_back(std::move(L));
    if (observer) observer(out.back());
  }
  return out;
}

std::vector<GridPoint> StitchedPath::points() const {
  std::vector<GridPoint> all;
  for (const PathSegment& s : segments) {
    for (GridPoint p : s.points) {
      if (all.empty() || !(all.back() == p)) all.push_back(p);
    }
  }
  return all;
}

StitchedPath stitchPath(const std::vector<LevelField>& levels, GridPoint start,
                        const StitchOptions& options) {
  options.validate();
  if (levels.empty()) throw InputError("stitchPath: no levels");
  const Problem& fine = levels.back().problem;
  const Cell sc = cellOf(start);
  if (!fine.nodes.contains(sc) || fine.nodes[sc] == Node::Obstacle) {
    throw InputError("start (" + detail::formatNumber(start.x) + "," +
                     detail::formatNumber(start.y) + ") is outside the map or on an obstacle");
  }
  StitchedPath out;
  GridPoint p = start;
  double t = 0.0;
  for (std::size_t i = 0; i < levels.size(); ++i) {
    const LevelField& L = levels[i];
    const bool finest = i + 1 == levels.size();
    t = std::max(t, L.ready_ms);  // the robot waits for this level if it had stopped
    if (!usable(L, p)) continue;  // this level does not cover the robot: wait for a finer one
    const double next_ready =
        finest ? std::numeric_limits<double>::infinity() : levels[i + 1].ready_ms;
    const StreamlineResult r =
        traceStreamline(L.problem, L.field, toLevel(p, L.scale), options.streamline);
    PathSegment seg;
    seg.level = L.level;
    seg.start_ms = t;
    seg.points.push_back(p);
    // Walk the level's path at the robot's speed until the next level is ready. On coarse
    // levels stop before a coarse goal block: the finish is left to a finer field.
    double budget = (next_ready - t) * options.speed;  // cells the robot can cover
    bool cut = false;
    for (std::size_t k = 1; k < r.points.size() && !cut; ++k) {
      const GridPoint q = fromLevel(r.points[k], L.scale);
      if (!finest && L.problem.at(cellOf(r.points[k])) == Node::Goal) break;
      const double step = std::hypot(q.x - p.x, q.y - p.y);
      if (step > budget) {
        const double a = budget / step;
        p = {p.x + a * (q.x - p.x), p.y + a * (q.y - p.y)};
        cut = true;
      } else {
        budget -= step;
        p = q;
      }
      if (!(seg.points.back() == p)) seg.points.push_back(p);
    }
    double length = 0.0;
    for (std::size_t k = 1; k < seg.points.size(); ++k) {
      length +=
          std::hypot(seg.points[k].x - seg.points[k - 1].x, seg.points[k].y - seg.points[k - 1].y);
    }
    seg.end_ms = t + length / options.speed;
    t = seg.end_ms;
    out.segments.push_back(std::move(seg));
    if (finest) {
      out.reached = r.reached();
      out.reason = r.reason;
      return out;
    }
  }
  out.reached = false;
  out.reason = "the start is cut off from every goal on the finest level";
  return out;
}

}  // namespace hbvp
