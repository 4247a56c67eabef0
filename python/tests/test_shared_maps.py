"""The Python field is the C++ solver's, bit for bit, on the shared maps (the CLI's .npy)."""
import numpy as np
import pytest

import hbvp
from conftest import SHARED, run_cli

# (file, the CLI's --goal X,Y) of maps the C++ suites solve too; eps 0 and 1.
MAPS = [("movingai/Berlin_0_512.map", (12, 497)), ("movingai/maze512-1-0.map", (1, 1)),
        ("movingai/AR0500SR.map", None), ("epic/umass.png", None),
        ("ros/turtlebot3_world/map.yaml", (199, 180))]

pytestmark = pytest.mark.skipif(not (SHARED / "maps").is_dir(), reason="no shared maps")


def goal_of(m, goal):
    if goal is not None:
        return [(goal[1], goal[0])]
    if m.goals.any():
        return None
    free = np.argwhere(~m.occupancy)
    return [tuple(free[len(free) // 2])]


@pytest.mark.parametrize("epsilon", [0.0, 1.0])
@pytest.mark.parametrize("file, goal", MAPS)
def test_same_bits_as_the_cli(tmp_path, file, goal, epsilon):
    path = SHARED / "maps" / file
    m = hbvp.read_map(path, goal_value=255 if file.endswith(".png") else None)
    goals = goal_of(m, goal)
    s = hbvp.solve(m, goals, epsilon=epsilon, direction=(0.0, 1.0))
    args = ["plan", path, "--field", tmp_path / "f.npy", "--epsilon", epsilon,
            "--direction", "1,0"]
    if file.endswith(".png"):
        args += ["--goal-value", 255]
    if goals is not None:
        args += ["--goal", f"{goals[0][1]},{goals[0][0]}"]
    code, _, err = run_cli(*args)
    assert code == 0, err
    cli = np.load(tmp_path / "f.npy")
    assert cli.shape == s.field.shape
    assert cli.tobytes() == s.field.tobytes()
    assert s.converged and hbvp.check(s).valid_fraction == 1.0
