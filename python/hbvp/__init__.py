"""hbvp: robot path planning with potential fields solved as boundary value problems.

Arrays follow numpy: a grid is indexed ``[row, col]`` with row 0 the map file's first (top)
row, and points and paths are ``(row, col)`` floats in cells, paths as (N, 2) arrays. The CLI
writes cells as ``X,Y``: X is the column and Y the row, so CLI ``--start 268,190`` is
``(190, 268)`` here. Directions are ``(d_row, d_col)`` too: ``direction=(0, 1)`` is the CLI's
``--direction 1,0``.

Bad input raises ValueError (TypeError for a wrong type, dtype or shape) with one line that
names the problem. Solves, traces and checks release the GIL, and Ctrl-C stops a long solve.
"""

import numbers

import numpy as np

from . import _hbvp
from ._hbvp import CheckReport, Error, Map, Path, Solution, SolveReport, check

__version__ = _hbvp.__version__

__all__ = [
    "CheckReport", "Error", "Exploration", "Map", "Path", "Replanner", "Solution",
    "SolveReport", "astar", "check", "dijkstra", "explore", "read_map", "solve",
    "solve_anytime", "write_png",
]


def read_map(path, unknown="obstacle", goal_value=None, costmap=False):
    """Reads a map file: Moving AI .map, ROS map_server .yaml, or a .png/.pgm image.

    unknown: "obstacle" or "free", how the planner treats unknown cells (Map.occupancy).
    goal_value: plain images only, the 8-bit grey value of goal pixels (Map.goals).
    costmap: read the file as a nav2 costmap (an 8-bit PGM/PNG of cost values, or a
    map_server YAML with mode: raw): 0-252 costs (Map.costs), 253 and 254 obstacles, 255
    unknown.
    """
    if goal_value is not None and not isinstance(goal_value, numbers.Integral):
        raise TypeError(f"goal_value: expected an integer in [0, 255], got {goal_value!r}")
    return _hbvp._read_map(str(path), unknown, goal_value, bool(costmap))


def _to_world(self, points):
    """(row, col) cell points, one (2,) or (N, 2), to world (x, y) metres (map_server)."""
    p = _points(points, "points")
    out = self._to_world(p)
    return out[0] if np.ndim(points) == 1 else out


def _to_cells(self, points):
    """World (x, y) metres, one (2,) or (N, 2), to (row, col) cell points (floats)."""
    p = _points(points, "points")
    out = self._to_cells(p)
    return out[0] if np.ndim(points) == 1 else out


def _with_costs(self, costs):
    """A new Map with a cost layer of nav2 values laid over this one: an (H, W) array of
    integers in [0, 255]; 253 and 254 become obstacles, 255 unknown, 0-252 costs (the higher of
    the map's and the layer's counts)."""
    a = np.asarray(costs)
    if a.ndim != 2 or a.shape != self.shape:
        raise TypeError(f"costs: expected an array of the map's shape {self.shape}, got shape "
                        f"{a.shape}")
    if not np.issubdtype(a.dtype, np.integer):
        raise TypeError(f"costs: expected integers in [0, 255], got dtype {a.dtype}")
    if a.size and (a.min() < 0 or a.max() > 255):
        raise ValueError(f"costs: values must lie in [0, 255], got [{a.min()}, {a.max()}]")
    return _hbvp._with_costs(self, np.ascontiguousarray(a, dtype=np.uint8))


def _inflated(self, inflation_radius, cost_scaling_factor=3.0, inscribed_radius=0.0):
    """A new Map with nav2's inflation layer: within inscribed_radius of an obstacle a cell is
    blocked (253), beyond it up to inflation_radius its cost is 252 exp(-F (d - r)). Metres
    where the map has a resolution, cells otherwise."""
    args = [_optional(v, numbers.Real, name) for v, name in (
        (inflation_radius, "inflation_radius"), (cost_scaling_factor, "cost_scaling_factor"),
        (inscribed_radius, "inscribed_radius"))]
    return _hbvp._inflated(self, *[float(v) for v in args])


Map.to_world = _to_world
Map.to_cells = _to_cells
Map.with_costs = _with_costs
Map.inflated = _inflated


# --- input checks: one clear error each, in numpy's (row, col) terms -------------------------

def _occupancy(occupancy):
    """Any (H, W) array-like of bool or integers (nonzero = obstacle) -> uint8 C array."""
    a = np.asarray(occupancy)
    if a.ndim != 2:
        raise TypeError(f"occupancy: expected a 2-D (H, W) array, got shape {a.shape}")
    if a.dtype != np.bool_ and not np.issubdtype(a.dtype, np.integer):
        raise TypeError(f"occupancy: expected a bool or integer array, got dtype {a.dtype}")
    if a.shape[0] < 1 or a.shape[1] < 1:
        raise ValueError(f"occupancy: the map is empty (shape {a.shape})")
    return np.ascontiguousarray(a != 0, dtype=np.uint8)


def _cells(cells, what):
    """A list of (row, col) integer pairs, or a (K, 2) integer array -> int64 (K, 2)."""
    a = np.asarray(cells)
    if a.size == 0:
        return np.zeros((0, 2), dtype=np.int64)
    if a.ndim == 1 and a.shape[0] == 2:
        a = a.reshape(1, 2)
    if a.ndim != 2 or a.shape[1] != 2:
        raise TypeError(f"{what}: expected (row, col) pairs, got an array of shape {a.shape}")
    if not np.issubdtype(a.dtype, np.integer):
        if not np.issubdtype(a.dtype, np.floating) or not np.all(np.equal(np.floor(a), a)):
            raise TypeError(f"{what}: expected integer (row, col) cells, got dtype {a.dtype}")
    return np.ascontiguousarray(a, dtype=np.int64)


def _goal_cells(goals, shape):
    """An (H, W) bool mask or (row, col) cells -> int64 (K, 2); None -> none (the map's own).
    Cells outside the map or inside an obstacle are refused by the C++ layer, in these terms."""
    if goals is None:
        return np.zeros((0, 2), dtype=np.int64)
    g = np.asarray(goals)
    if g.dtype == np.bool_ and g.ndim == 2:
        if g.shape != shape:
            raise TypeError(f"goals: a mask of shape {g.shape} for a map of shape {shape}")
        cells = np.argwhere(g).astype(np.int64)
    else:
        cells = _cells(g, "goals")
    if len(cells) == 0:
        raise ValueError("goals: no goal cell")
    return cells


def _map_input(occupancy):
    """A Map as it is; an array-like as a Map of its obstacles."""
    if isinstance(occupancy, Map):
        return occupancy
    return _hbvp._map_from_array(_occupancy(occupancy))


def _points(points, what):
    a = np.asarray(points, dtype=float) if not isinstance(points, np.ndarray) else points
    if a.ndim == 1 and a.shape[0] == 2:
        a = a.reshape(1, 2)
    if a.ndim != 2 or a.shape[1] != 2:
        raise TypeError(f"{what}: expected (row, col) points, got an array of shape {a.shape}")
    if not np.issubdtype(a.dtype, np.number):
        raise TypeError(f"{what}: expected numbers, got dtype {a.dtype}")
    a = np.ascontiguousarray(a, dtype=np.float64)
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{what}: every coordinate must be finite")
    return a


def _point(point, what):
    return tuple(float(v) for v in _points(point, what)[0])


def _direction(direction):
    d = np.asarray(direction, dtype=float)
    if d.shape != (2,) or not np.all(np.isfinite(d)):
        raise TypeError(f"direction: expected (d_row, d_col), got {direction!r}")
    return (float(d[0]), float(d[1]))


def _problem_input(occupancy, goals):
    """(Map, goal cells) from a Map or an array; goals None: the Map's own."""
    if goals is None and not isinstance(occupancy, Map):
        raise ValueError("goals: required with an occupancy array (a mask or (row, col) cells)")
    m = _map_input(occupancy)
    return m, _goal_cells(goals, m.shape)


def _optional(value, kind, what):
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, kind):
        raise TypeError(f"{what}: expected a number, got {value!r}")
    return value


def _weight(cost_weight):
    if isinstance(cost_weight, bool) or not isinstance(cost_weight, numbers.Real):
        raise TypeError(f"cost_weight: expected a number, got {cost_weight!r}")
    return float(cost_weight)


def _solve_args(epsilon, direction, method, tolerance, time_limit, threads, cost_weight=1.0):
    if isinstance(epsilon, bool) or not isinstance(epsilon, numbers.Real):
        raise TypeError(f"epsilon: expected a number, got {epsilon!r}")
    if not isinstance(method, str):
        raise TypeError(f"method: expected a string, got {method!r}")
    return dict(epsilon=float(epsilon), direction=_direction(direction), method=method,
                cost_weight=_weight(cost_weight),
                tolerance=_optional(tolerance, numbers.Real, "tolerance"),
                time_limit=_optional(time_limit, numbers.Real, "time_limit"),
                threads=_optional(threads, numbers.Integral, "threads"))


# --- the API ------------------------------------------------------------------------------

def solve(occupancy, goals=None, *, epsilon=0.0, direction=(1.0, 0.0), method="hbvp",
          tolerance=None, time_limit=None, threads=None, max_iterations=None, paper=False,
          cost_weight=1.0):
    """Solves the BVP on a map and returns a Solution (its field is ln q, float64 (H, W)).

    occupancy: an (H, W) array-like of bool or integers (nonzero = obstacle), or a Map.
    goals: an (H, W) bool mask or (row, col) cells; None with a Map: the map's goals.
    epsilon, direction: the drift eps * v of eq. (1), v = (d_row, d_col), eps in [0, 2).
    method: "hbvp" (the default solver), "hbvp-paper", "sor", "gs", "gs-rb" or "loggs".
    tolerance: the stopping rule's tolerance (default: the method's, as the CLI's).
    time_limit: seconds (None: no limit). threads: None or 0 = all hardware threads.
    paper: HBVP as the paper's Algorithms 1-2 line by line.
    cost_weight: W of a Map's traversal costs (Map.costs): across cells of cost c, ln q falls
    by W c / 252 more per cell; 0 ignores them; in [0, 10].
    A solve that stops short returns a Solution whose report says why (converged False);
    tracing it raises hbvp.Error.
    """
    m, cells = _problem_input(occupancy, goals)
    args = _solve_args(epsilon, direction, method, tolerance, time_limit, threads, cost_weight)
    return _hbvp._solve(m, cells, paper=bool(paper),
                        max_iterations=_optional(max_iterations, numbers.Integral,
                                                 "max_iterations"), **args)


def solve_anytime(occupancy, goals=None, *, on_level=None, levels=0, min_side=16, epsilon=0.0,
                  direction=(1.0, 0.0), method="hbvp", tolerance=None, time_limit=None,
                  threads=None, cost_weight=1.0):
    """Coarse-to-fine: solves a pyramid of coarser maps first (paper, Sec. III-IV).

    on_level(level, field, ready_ms) is called as each level is ready, coarsest first
    (level k has cells 2**k map cells wide; level 0 is the map). Returns the levels'
    Solutions, coarsest first; each has .level, .scale and .ready_ms.
    """
    if on_level is not None and not callable(on_level):
        raise TypeError("on_level: expected a callable (level, field, ready_ms)")
    m, cells = _problem_input(occupancy, goals)
    args = _solve_args(epsilon, direction, method, tolerance, time_limit, threads, cost_weight)
    return _hbvp._solve_anytime(m, cells, paper=False, levels=int(levels),
                                min_side=int(min_side), on_level=on_level, **args)


def astar(occupancy, start, goal, connectivity=8, cost_weight=1.0):
    """A* from start to goal, (row, col) cells: a Path of cell centres (length in cells).
    occupancy: an (H, W) array-like (nonzero = obstacle) or a Map. A Map's costs count with
    NavFn's model (50 + 0.8 c per cell; Path.cost) unless cost_weight is 0."""
    return _hbvp._astar(_map_input(occupancy), _cells(start, "start"), _cells(goal, "goal"),
                        connectivity, _weight(cost_weight))


def dijkstra(occupancy, goals=None, connectivity=8, cost_weight=1.0):
    """Path length (cells) from every cell to the nearest goal, float64 (H, W); inf where
    unreachable. The full field a Dijkstra planner (ROS navfn) computes. goals None: a Map's
    own goals. With a Map's costs (cost_weight > 0): NavFn's cost, in free steps."""
    m = _map_input(occupancy)
    return _hbvp._dijkstra(m, _goal_cells(goals, m.shape), connectivity, _weight(cost_weight))


class Exploration:
    """What explore() found: the field whose goals are the frontier (solution), the path from
    the start (path), where it ended (frontier: a (row, col) cell, or None when the path did
    not reach one), that cluster's size in cells (cluster_size, 0 when none) and every
    cluster (frontiers: a list of (K, 2) int64 (row, col) arrays)."""

    def __init__(self, solution, path, frontier, cluster, frontiers):
        self.solution = solution
        self.path = path
        self.frontier = frontier
        self.frontiers = frontiers
        self.cluster_size = 0 if cluster is None else len(frontiers[cluster])

    def __repr__(self):
        where = "no frontier reached" if self.frontier is None else \
            f"frontier {self.frontier}, a cluster of {self.cluster_size} cells"
        return f"<hbvp.Exploration {len(self.frontiers)} clusters, {where}>"


def explore(map, start, *, min_cluster_size=5, epsilon=0.0, direction=(1.0, 0.0),
            cost_weight=1.0, method="hbvp", tolerance=None, time_limit=None, threads=None):
    """Leads the robot from start ((row, col), sub-cell allowed) to the frontier: the goals
    are the free cells next to unknown ones, in 8-connected clusters of at least
    min_cluster_size cells, and one field is solved for all of them (unknown cells are
    obstacles). Raises ValueError for a start outside the map or not on a free cell, and for
    a map with no frontier. Returns an Exploration."""
    if not isinstance(map, Map):
        raise TypeError("map: expected an hbvp.Map (read_map), whose unknown cells it explores")
    if isinstance(min_cluster_size, bool) or not isinstance(min_cluster_size, numbers.Integral):
        raise TypeError(f"min_cluster_size: expected an integer, got {min_cluster_size!r}")
    args = _solve_args(epsilon, direction, method, tolerance, time_limit, threads, cost_weight)
    out = _hbvp._explore(map, _point(start, "start"), int(min_cluster_size), **args)
    return Exploration(*out)


def write_png(path, solution, paths=(), *, scale=0, arrows=False):
    """The CLI's picture: ln q on a log colour scale, obstacles, goals and paths (Path objects
    or (N, 2) (row, col) arrays, drawn in the CLI's colours). The file is written whole or
    not at all."""
    if not isinstance(solution, Solution):
        raise TypeError("solution: expected an hbvp.Solution")
    drawn = [_points(p.points if isinstance(p, Path) else p, "paths") for p in paths]
    _hbvp._write_png(str(path), solution, drawn, int(scale), bool(arrows))


class Replanner:
    """A map, its goals and a field kept between edits (paper, Sec. IV-A).

    Edits and goal moves are collected, then solve() applies them in one step and re-solves
    warm from the previous field, to the same stopping rule as a cold solve.
    Rectangles are half-open (row0, col0, row1, col1), as numpy's mask[row0:row1, col0:col1].
    """

    def __init__(self, occupancy, goals=None, *, epsilon=0.0, direction=(1.0, 0.0),
                 tolerance=None, threads=None, cost_weight=1.0):
        m, cells = _problem_input(occupancy, goals)
        self._shape = m.shape
        args = _solve_args(epsilon, direction, "hbvp", tolerance, None, threads, cost_weight)
        self._cpp = _hbvp._Replanner(m, cells, args["epsilon"], args["direction"],
                                     args["tolerance"], args["threads"], args["cost_weight"])

    def _rects(self, mask_or_rects):
        shape = self._shape
        a = np.asarray(mask_or_rects)
        if a.dtype == np.bool_ and a.ndim == 2:
            if a.shape != shape:
                raise TypeError(f"mask of shape {a.shape} for a map of shape {shape}")
            rects = []
            for r in np.flatnonzero(a.any(axis=1)):  # each row's runs of True
                row = np.concatenate(([False], a[r], [False])).astype(np.int8)
                edges = np.flatnonzero(np.diff(row))
                rects.extend((r, c0, r + 1, c1) for c0, c1 in zip(edges[::2], edges[1::2]))
            return np.asarray(rects, dtype=np.int64).reshape(-1, 4)
        if a.size == 0:
            return np.zeros((0, 4), dtype=np.int64)
        if a.ndim == 1 and a.shape[0] == 4:
            a = a.reshape(1, 4)
        if a.ndim != 2 or a.shape[1] != 4 or not np.issubdtype(a.dtype, np.integer):
            raise TypeError("expected an (H, W) bool mask or integer rectangles "
                            f"(row0, col0, row1, col1), got shape {a.shape}, dtype {a.dtype}")
        for r0, c0, r1, c1 in a:
            if not (0 <= r0 < r1 <= shape[0] and 0 <= c0 < c1 <= shape[1]):
                raise ValueError(f"rectangle ({r0}, {c0}, {r1}, {c1}): must satisfy "
                                 f"0 <= row0 < row1 <= {shape[0]} and 0 <= col0 < col1 <= "
                                 f"{shape[1]}")
        return np.ascontiguousarray(a, dtype=np.int64)

    def set_obstacles(self, mask_or_rects):
        """Cells that become obstacles (a goal cell covered stops being a goal)."""
        rects = self._rects(mask_or_rects)
        self._cpp.set_obstacles(rects)

    def set_free(self, mask_or_rects):
        """Cells that become free."""
        rects = self._rects(mask_or_rects)
        self._cpp.set_free(rects)

    def move_goal(self, goals):
        """New goal cells ((row, col) cells or a mask), replacing the old ones."""
        self._cpp.move_goal(_goal_cells(goals, self._shape))

    def solve(self):
        """Applies the pending edits and goal move and re-solves warm: a Solution."""
        return self._cpp.solve()

    @property
    def solution(self):
        """The current Solution (as of the last solve())."""
        return self._cpp.solution

    @property
    def last_step(self):
        """The last step's report (cells_changed, warm, time_ms, solve), as `hbvp replan
        --json`; None before the first edit."""
        return self._cpp.last_step
