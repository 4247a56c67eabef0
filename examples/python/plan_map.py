#!/usr/bin/env python3
"""Plans on a map and draws the field, streamlines and the A* path with matplotlib.

  /usr/bin/python3 examples/python/plan_map.py [MAP] [--goal ROW COL] [--out plan.png]

Without arguments: the bundled arena2 map, goal (112, 1) (the CLI's --goal 1,112).
"""
import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")  # files only: no display needed
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import hbvp  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]

ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument("map", nargs="?", default=ROOT / "data/maps/arena2.map")
ap.add_argument("--goal", nargs=2, type=int, metavar=("ROW", "COL"), default=(112, 1))
ap.add_argument("--out", default="plan.png")
args = ap.parse_args()

m = hbvp.read_map(args.map)
goal = tuple(args.goal)
solution = hbvp.solve(m, [goal])
print(solution.report.brief())

# Starts: a few free cells spread over the map, the farthest (by Dijkstra) among them first.
distance = hbvp.dijkstra(m, [goal])
free = np.argwhere(np.isfinite(distance))
starts = free[np.linspace(0, len(free) - 1, 6).astype(int)]
starts = starts[np.argsort(-distance[tuple(starts.T)])]
paths = solution.trace_many(starts.astype(float))
a_star = hbvp.astar(m, tuple(starts[0]), goal)

fig, ax = plt.subplots(figsize=(8, 8 * m.shape[0] / m.shape[1]))
field = np.where(np.isfinite(solution.field), solution.field, np.nan)
ax.imshow(field, cmap="viridis", interpolation="nearest")  # ln q: the log scale of the PNG
ax.imshow(np.ma.masked_where(~m.occupancy, m.occupancy), cmap="gray_r", vmin=0, vmax=1.5,
          interpolation="nearest")
for p in paths:  # points are (row, col): x = col, y = row
    ax.plot(p.points[:, 1], p.points[:, 0], "w-", lw=1.2)
ax.plot(a_star.points[:, 1], a_star.points[:, 0], "r--", lw=1, label="A*")
ax.plot(goal[1], goal[0], "m*", ms=12, label="goal")
ax.legend(loc="lower right")
ax.set_title(f"hbvp: {pathlib.Path(str(args.map)).name}, streamline {paths[0].length:.0f} "
             f"cells, A* {a_star.length:.0f}")
fig.savefig(args.out, dpi=100, bbox_inches="tight")
print(f"wrote {args.out}: {len(paths)} streamlines, all reached: {all(p.reached for p in paths)}")
