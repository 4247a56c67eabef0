"""Input conversion and checks: numpy in, numpy out, one clear error for bad input."""
import numpy as np
import pytest

import hbvp
from conftest import ARENA_GOAL, DATA, SHARED, run_cli


def test_version_matches_the_cli():
    code, out, _ = run_cli("--version")
    assert code == 0
    assert hbvp.__version__ in out
    assert hbvp.__version__.count(".") == 2


def test_read_map_gives_numpy_masks(arena):
    assert arena.occupancy.shape == (209, 281) == arena.shape
    assert arena.occupancy.dtype == np.bool_
    assert arena.goals.dtype == np.bool_ and not arena.goals.any()
    assert arena.resolution is None and arena.origin is None
    assert not arena.occupancy[ARENA_GOAL]
    assert arena.occupancy[0, 0]


def test_read_map_errors_are_value_errors(tmp_path):
    with pytest.raises(ValueError, match="missing.map"):
        hbvp.read_map(tmp_path / "missing.map")
    bad = tmp_path / "bad.map"
    bad.write_text("type octile\nheight x\n")
    with pytest.raises(ValueError, match="bad.map:2"):
        hbvp.read_map(bad)
    with pytest.raises(ValueError, match="unknown"):
        hbvp.read_map(DATA / "maps/arena2.map", unknown="maybe")
    with pytest.raises(ValueError, match="goal_value"):
        hbvp.read_map(DATA / "maps/arena2.map", goal_value=300)


@pytest.mark.skipif(not (SHARED / "maps/ros").is_dir(), reason="no shared maps")
def test_world_coordinates_round_trip():
    m = hbvp.read_map(SHARED / "maps/ros/turtlebot3_world/map.yaml")
    assert m.resolution == pytest.approx(0.05)
    assert len(m.origin) == 3
    cells = np.array([[0.0, 0.0], [10.0, 20.5], [383.0, 383.0]])
    world = m.to_world(cells)
    assert world.shape == (3, 2)
    np.testing.assert_allclose(m.to_cells(world), cells, atol=1e-9)
    # Row 0 is the top of the map: going down the rows goes down in world y.
    assert world[1, 1] < world[0, 1]
    np.testing.assert_allclose(m.to_world((10.0, 20.5)), world[1])


def test_map_without_geometry_has_no_world_coordinates(arena):
    with pytest.raises(ValueError, match="geometry"):
        arena.to_world((1.0, 2.0))


def test_occupancy_accepts_bool_int_and_lists():
    occ = np.zeros((9, 12), dtype=bool)
    occ[4, 2:10] = True
    a = hbvp.solve(occ, [(0, 0)]).field
    b = hbvp.solve(occ.astype(np.int32) * 7, [(0, 0)]).field
    c = hbvp.solve(occ.astype(int).tolist(), [(0, 0)]).field
    d = hbvp.solve(np.asfortranarray(occ), np.array([[0, 0]])).field
    mask = np.zeros_like(occ)
    mask[0, 0] = True
    e = hbvp.solve(occ, mask).field
    for f in (b, c, d, e):
        assert np.array_equal(a, f)


@pytest.mark.parametrize("occupancy, error", [
    (np.zeros(10, dtype=bool), TypeError),
    (np.zeros((4, 4, 2), dtype=bool), TypeError),
    (np.zeros((4, 4)), TypeError),  # float: ambiguous, not guessed
    (np.zeros((0, 4), dtype=bool), ValueError),
    ([["a", "b"]], TypeError),
])
def test_bad_occupancy(occupancy, error):
    with pytest.raises(error, match="occupancy"):
        hbvp.solve(occupancy, [(0, 0)])


def test_bad_goals():
    occ = np.zeros((8, 8), dtype=bool)
    occ[3, 3] = True
    with pytest.raises(ValueError, match=r"goal \(3, 3\) is inside an obstacle"):
        hbvp.solve(occ, [(3, 3)])
    with pytest.raises(ValueError, match=r"goal \(8, 0\) is outside the 8 x 8 map"):
        hbvp.solve(occ, [(8, 0)])
    with pytest.raises(ValueError, match="no goal"):
        hbvp.solve(occ, np.zeros((8, 8), dtype=bool))
    with pytest.raises(ValueError, match="required"):
        hbvp.solve(occ)
    with pytest.raises(TypeError, match="goals"):
        hbvp.solve(occ, np.zeros((4, 4), dtype=bool))
    with pytest.raises(TypeError, match="integer"):
        hbvp.solve(occ, [(0.5, 1)])
    with pytest.raises(TypeError, match="goals"):
        hbvp.solve(occ, [(0, 1, 2)])


@pytest.mark.parametrize("kwargs, match", [
    (dict(epsilon=2.5), "epsilon"),
    (dict(epsilon=-0.1), "epsilon"),
    (dict(direction=(0.0, 0.0)), "direction"),
    (dict(method="fmm"), "method"),
    (dict(tolerance=-1.0), "tolerance"),
    (dict(time_limit=-1.0), "time_limit"),
    (dict(threads=-2), "threads"),
    (dict(max_iterations=0), "max_iterations"),
])
def test_bad_options_are_value_errors(kwargs, match):
    occ = np.zeros((8, 8), dtype=bool)
    with pytest.raises(ValueError, match=match):
        hbvp.solve(occ, [(0, 0)], **kwargs)


@pytest.mark.parametrize("kwargs", [dict(epsilon="1"), dict(threads=1.5), dict(tolerance="x"),
                                    dict(direction=(1, 2, 3)), dict(method=3)])
def test_wrong_option_types_are_type_errors(kwargs):
    with pytest.raises(TypeError):
        hbvp.solve(np.zeros((8, 8), dtype=bool), [(0, 0)], **kwargs)


def test_field_is_the_cpp_buffer_without_a_copy(arena):
    s = hbvp.solve(arena, [ARENA_GOAL])
    f = s.field
    assert f.dtype == np.float64 and f.shape == arena.shape
    assert not f.flags.writeable and f.flags.c_contiguous
    assert f.base is s  # a view of the solution's own buffer
    assert np.shares_memory(f, s.field)
    assert f[ARENA_GOAL] == 0.0
    assert np.isneginf(f[arena.occupancy]).all()
    del s
    assert np.isfinite(f[ARENA_GOAL])  # the array keeps the buffer alive


@pytest.mark.skipif(not (SHARED / "maps/ros").is_dir(), reason="no shared maps")
def test_unknown_cells_follow_the_policy():
    path = SHARED / "maps/ros/turtlebot3_world/map.yaml"
    as_obstacle, as_free = hbvp.read_map(path), hbvp.read_map(path, unknown="free")
    unknown = as_obstacle.unknown
    assert unknown.any() and np.array_equal(unknown, as_free.unknown)
    assert as_obstacle.occupancy[unknown].all() and not as_free.occupancy[unknown].any()
    cell = tuple(int(v) for v in np.argwhere(unknown)[0])
    with pytest.raises(ValueError, match="unknown cell"):
        hbvp.solve(as_obstacle, [cell])
    s = hbvp.solve(as_free, [cell], tolerance=1e-4)
    assert s.field[cell] == 0.0
