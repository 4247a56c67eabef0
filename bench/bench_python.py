#!/usr/bin/env python3
"""Python bindings: the cost of crossing into Python, and solves on two Python threads.

  PYTHONPATH=build/test/python /usr/bin/python3 bench/bench_python.py [--repeat 7]

1. Conversion: hbvp.solve(map, goals, threads=1) wall time in Python against the C++ solve's
   own time (report.time_ms) of the same call; the difference is the bindings' work (input
   checks, the uint8 copy, building the Problem, handing the field over), median of the runs.
2. The GIL: two Python threads each solving a map with threads=1, against one such solve
   alone; with the GIL released during solves the pair takes about as long as one on a
   machine with two free cores.
Medians, measured side by side in one run. Needs ../shared/maps (HBVP_SHARED_DIR).
"""
import argparse
import os
import pathlib
import statistics
import threading
import time

import hbvp

ROOT = pathlib.Path(__file__).resolve().parents[1]
SHARED = pathlib.Path(os.environ.get("HBVP_SHARED_DIR", ROOT.parent / "shared")) / "maps"
MAPS = [("movingai/Berlin_0_512.map", None), ("epic/willow_garage.png", 255)]


def load(file, goal_value):
    m = hbvp.read_map(SHARED / file, goal_value=goal_value)
    if m.goals.any():
        return m, None
    rows = (SHARED / (file + ".scen")).read_text().splitlines()[1:]
    longest = max((r.split("\t") for r in rows if r.strip()), key=lambda f: float(f[8]))
    return m, [(int(longest[7]), int(longest[6]))]  # the longest row's goal, (row, col)


def conversion(repeat):
    print("| map | Python wall (ms) | C++ solve (ms) | bindings (ms) | share of the solve |")
    print("|---|---|---|---|---|")
    for file, gv in MAPS:
        m, goals = load(file, gv)
        walls, cpps = [], []
        for _ in range(repeat):
            t0 = time.perf_counter()
            s = hbvp.solve(m, goals, threads=1)
            walls.append(1e3 * (time.perf_counter() - t0))
            cpps.append(s.report.time_ms)
        w, c = statistics.median(walls), statistics.median(cpps)
        extra = statistics.median(a - b for a, b in zip(walls, cpps))
        print(f"| {pathlib.Path(file).name} | {w:.1f} | {c:.1f} | {extra:.2f} | "
              f"{100 * extra / c:.1f}% |")


def two_threads(repeat):
    m, goals = load(*MAPS[0])
    one, two = [], []
    for _ in range(repeat):
        t0 = time.perf_counter()
        hbvp.solve(m, goals, threads=1)
        one.append(time.perf_counter() - t0)
        ts = [threading.Thread(target=hbvp.solve, args=(m, goals), kwargs={"threads": 1})
              for _ in range(2)]
        t0 = time.perf_counter()
        [t.start() for t in ts]
        [t.join() for t in ts]
        two.append(time.perf_counter() - t0)
    a, b = 1e3 * statistics.median(one), 1e3 * statistics.median(two)
    print(f"\n| {pathlib.Path(MAPS[0][0]).name}, threads=1 | one solve (ms) | two Python threads "
          f"at once (ms) | ratio |\n|---|---|---|---|\n| | {a:.1f} | {b:.1f} | {b / a:.2f}x |")


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=7)
    args = ap.parse_args()
    print(f"hbvp {hbvp.__version__}, {os.cpu_count()} hardware threads, load average "
          f"{' '.join(f'{x:.2f}' for x in os.getloadavg())}\n")
    conversion(args.repeat)
    two_threads(args.repeat)
