"""Costs, inflation and exploration from Python: the same fields as the CLI's, and errors as
ValueError / TypeError."""
import numpy as np
import pytest

import hbvp
from conftest import DATA, cli_json

TWO_ROUTES = DATA / "maps/two_routes.map"
OFFICE = DATA / "maps/office_partial.yaml"


def upper_corridor_layer(shape):
    c = np.zeros(shape, dtype=np.uint8)
    c[1:6, 10:54] = 252
    return c


def test_the_path_takes_the_cheap_route_as_the_weight_grows():
    m = hbvp.read_map(TWO_ROUTES)
    costed = m.with_costs(upper_corridor_layer(m.shape))
    assert costed.costs[3, 20] == 252 and m.costs.max() == 0  # a new Map; the old one stays
    deepest = [hbvp.solve(costed, [(3, 3)], cost_weight=w).trace((3, 60)).points[:, 0].max()
               for w in (0, 4)]
    assert deepest[0] < 10 < 30 < deepest[1]


def test_uniform_costs_give_the_homogeneous_field():
    m = hbvp.read_map(TWO_ROUTES)
    plain = hbvp.solve(m, [(3, 3)])
    uniform = hbvp.solve(m.with_costs(np.full(m.shape, 100, dtype=np.uint8)), [(3, 3)])
    assert np.array_equal(plain.field, uniform.field)


def test_same_field_as_the_cli(tmp_path):
    m = hbvp.read_map(OFFICE).inflated(0.4, 3.0, 0.1)
    s = hbvp.solve(m, [(50, 20)], cost_weight=2)
    npy = tmp_path / "f.npy"
    cli_json("plan", OFFICE, "--goal", "20,50", "--inflation-radius", 0.4,
             "--cost-scaling-factor", 3, "--inscribed-radius", 0.1, "--cost-weight", 2,
             "--field", npy)
    assert np.array_equal(np.load(npy), s.field)


def test_costmap_values_and_navfn_search(tmp_path):
    pgm = tmp_path / "c.pgm"
    values = np.array([[0, 100, 252], [253, 254, 255]], dtype=np.uint8)
    pgm.write_bytes(b"P5\n3 2\n255\n" + values.tobytes())
    m = hbvp.read_map(pgm, costmap=True)
    assert m.occupancy.tolist() == [[False, False, False], [True, True, True]]
    assert m.unknown.tolist() == [[False, False, False], [False, False, True]]
    assert m.costs[0].tolist() == [0, 100, 252]
    a = hbvp.astar(m, (0, 0), (0, 2))
    assert a.cost == pytest.approx(1 * (1 + 0.016 * 100) + 1 * (1 + 0.016 * 252))
    assert hbvp.astar(m, (0, 0), (0, 2), cost_weight=0).cost == pytest.approx(2.0)


def test_bad_costs_and_weights():
    m = hbvp.read_map(TWO_ROUTES)
    with pytest.raises(ValueError, match="cost_weight"):
        hbvp.solve(m, [(3, 3)], cost_weight=11)
    with pytest.raises(TypeError, match="shape"):
        m.with_costs(np.zeros((3, 3), dtype=np.uint8))
    with pytest.raises(ValueError, match="255"):
        m.with_costs(np.full(m.shape, 300))
    with pytest.raises(ValueError, match="inflation"):
        m.inflated(-1.0)


def test_explore_ends_at_the_frontier():
    m = hbvp.read_map(OFFICE)
    e = hbvp.explore(m, (50, 20))
    assert e.path.reached and e.frontier is not None and e.cluster_size >= 5
    r, c = e.frontier
    assert m.unknown[r - 1:r + 2, c - 1:c + 2].any()
    assert any((f == np.array(e.frontier)).all(axis=1).any() for f in e.frontiers)
    assert hbvp.check(e.solution).valid_fraction == 1.0
    j = cli_json("explore", OFFICE, "--start", "20,50")
    assert j["frontier"] == [c, r] and j["cluster_size"] == e.cluster_size
    with pytest.raises(ValueError, match="unknown"):
        hbvp.explore(m, (50, 150))
    with pytest.raises(ValueError, match="min_cluster_size"):
        hbvp.explore(m, (50, 20), min_cluster_size=0)
    with pytest.raises(TypeError):
        hbvp.explore(np.zeros((4, 4), dtype=bool), (1, 1))


def test_replanner_and_anytime_take_costs():
    m = hbvp.read_map(TWO_ROUTES)
    costed = m.with_costs(upper_corridor_layer(m.shape))
    r = hbvp.Replanner(costed, [(3, 3)], cost_weight=4)
    cold = r.solve()
    assert cold.trace((3, 60)).points[:, 0].max() > 30  # the free, lower route
    r.set_obstacles([(33, 30, 39, 31)])  # close the lower route: the costly one is left
    warm = r.solve()
    assert warm.report.converged
    assert warm.trace((3, 60)).points[:, 0].max() < 10
    levels = hbvp.solve_anytime(costed, [(3, 3)], cost_weight=4)
    assert levels[-1].report.converged
    assert levels[-1].trace((3, 60)).points[:, 0].max() > 30
