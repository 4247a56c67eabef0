"""Paths on a solved field, the search baselines, and the CLI's picture."""
import numpy as np
import pytest

import hbvp
from conftest import ARENA, ARENA_GOAL, cli_json, run_cli

STARTS = [(190, 268), (207, 273), (60, 110), (150, 130)]  # the demo's --start X,Y as (row, col)


@pytest.fixture(scope="module")
def solved(arena):
    return hbvp.solve(arena, [ARENA_GOAL])


def test_trace_reaches_the_goal_as_the_cli(solved):
    p = solved.trace(STARTS[0])
    assert p.reached and p.status == "reached" and p.reason == ""
    assert p.points.shape[1] == 2 and p.points.dtype == np.float64
    np.testing.assert_array_equal(p.points[0], STARTS[0])
    assert np.hypot(*(p.points[-1] - ARENA_GOAL)) <= 1.0
    cli = cli_json("plan", ARENA, "--goal", "1,112", "--start", "268,190")["paths"][0]
    assert p.length == pytest.approx(cli["length_cells"], rel=1e-12)
    assert p.min_clearance == pytest.approx(cli["min_clearance_cells"], rel=1e-12)
    np.testing.assert_array_equal(p.points[:, ::-1], np.array(cli["points"]))


def test_trace_many(solved):
    paths = solved.trace_many(STARTS)
    assert len(paths) == len(STARTS) and all(p.reached for p in paths)
    one = solved.trace(STARTS[2])
    np.testing.assert_array_equal(paths[2].points, one.points)


def test_start_on_an_obstacle_is_an_unreached_path(solved, arena):
    r, c = np.argwhere(arena.occupancy)[0]
    p = solved.trace((float(r), float(c)))
    assert not p.reached and p.status == "start-on-obstacle"
    assert "on an obstacle" in p.reason
    with pytest.raises(ValueError, match="outside"):
        solved.trace((-5.0, 3.0))
    with pytest.raises(TypeError):
        solved.trace_many(np.zeros((3, 3)))


def test_cut_off_start_is_unreachable():
    occ = np.zeros((10, 10), dtype=bool)
    occ[5, :] = True
    s = hbvp.solve(occ, [(0, 0)])
    p = s.trace((8, 8))
    assert not p.reached and p.status == "unreachable" and p.reason
    assert np.isneginf(s.field[8, 8])


def test_astar_and_dijkstra_agree(arena):
    d = hbvp.dijkstra(arena, [ARENA_GOAL])
    assert d.dtype == np.float64 and d.shape == arena.shape
    assert d[ARENA_GOAL] == 0 and np.isinf(d[arena.occupancy]).all()
    a = hbvp.astar(arena.occupancy, STARTS[0], ARENA_GOAL)
    assert a.reached and a.expanded > 0
    assert a.length == pytest.approx(d[STARTS[0]])
    np.testing.assert_array_equal(a.points[0], STARTS[0])
    np.testing.assert_array_equal(a.points[-1], ARENA_GOAL)
    four = hbvp.astar(arena.occupancy, STARTS[0], ARENA_GOAL, connectivity=4)
    assert four.length >= a.length
    assert hbvp.dijkstra(arena.occupancy, [ARENA_GOAL], connectivity=4)[STARTS[0]] == four.length


def test_search_errors(arena):
    r, c = np.argwhere(arena.occupancy)[0]
    with pytest.raises(ValueError, match="inside an obstacle"):
        hbvp.astar(arena.occupancy, (int(r), int(c)), ARENA_GOAL)
    with pytest.raises(ValueError, match="outside"):
        hbvp.astar(arena.occupancy, STARTS[0], (500, 0))
    with pytest.raises(ValueError, match="connectivity"):
        hbvp.astar(arena.occupancy, STARTS[0], ARENA_GOAL, connectivity=6)
    occ = np.zeros((5, 5), dtype=bool)
    occ[2, :] = True
    cut = hbvp.astar(occ, (0, 0), (4, 4))
    assert not cut.reached and len(cut.points) == 0


def test_check_gives_the_clis_figures(solved):
    v = hbvp.check(solved)
    cli = cli_json("check", ARENA, "--goal", "1,112")
    assert v.to_dict() == {k: cli[k] for k in
                           ("reachable_cells", "valid_cells", "valid_fraction", "invalid_examples")}
    assert v.valid_fraction == 1.0 and v.invalid_examples.shape == (0, 2)
    with pytest.raises(ValueError, match="threads"):
        hbvp.check(solved, threads=-1)


def test_write_png_is_the_clis_picture(solved, tmp_path):
    paths = solved.trace_many(STARTS)
    hbvp.write_png(tmp_path / "py.png", solved, paths)
    args = ["plan", ARENA, "--goal", "1,112", "--png", tmp_path / "cli.png"]
    for r, c in STARTS:
        args += ["--start", f"{c},{r}"]
    code, _, err = run_cli(*args)
    assert code == 0, err
    assert (tmp_path / "py.png").read_bytes() == (tmp_path / "cli.png").read_bytes()


def test_write_png_errors(solved, tmp_path):
    with pytest.raises(ValueError, match="scale"):
        hbvp.write_png(tmp_path / "a.png", solved, scale=100)
    with pytest.raises(hbvp.Error):
        hbvp.write_png(tmp_path / "no/such/dir/a.png", solved)
    assert not (tmp_path / "no").exists()
    with pytest.raises(TypeError, match="Solution"):
        hbvp.write_png(tmp_path / "a.png", solved.field)
    hbvp.write_png(tmp_path / "b.png", solved, [np.array([[190.0, 268.0], [150.0, 130.0]])],
                   arrows=True)
    assert (tmp_path / "b.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
