"""Replanning: edits and goal moves, then a warm solve that equals a cold one."""
import numpy as np
import pytest

import hbvp
from conftest import ARENA_GOAL


def assert_warm_equals_cold(warm, occupancy, goals):
    cold = hbvp.solve(occupancy, goals)
    assert warm.converged and cold.converged
    assert warm.report.max_relative_residual <= 1e-6
    assert np.array_equal(np.isfinite(warm.field), np.isfinite(cold.field))
    finite = np.isfinite(cold.field)
    # Both meet the relative residual 1e-6; their distance is bounded by the problem's
    # condition, as in the C++ suite (test_default_solver): 1e-3 in ln q.
    np.testing.assert_allclose(warm.field[finite], cold.field[finite], rtol=0, atol=1e-3)
    assert hbvp.check(warm).valid_fraction == 1.0


def test_edits_then_warm_solve(arena):
    r = hbvp.Replanner(arena, [ARENA_GOAL])
    assert r.last_step is None and r.solution.converged
    occ = arena.occupancy.copy()
    r.set_obstacles([(150, 200, 160, 210)])
    occ[150:160, 200:210] = True
    mask = np.zeros_like(occ)
    mask[100:104, 50:60] = True
    mask[100, 70] = True
    r.set_obstacles(mask)
    occ |= mask
    s = r.solve()
    step = r.last_step
    assert step["warm"] and step["solve"]["warm_started"]
    assert step["cells_changed"] == int((occ != arena.occupancy).sum())
    assert_warm_equals_cold(s, occ, [ARENA_GOAL])
    r.set_free([(150, 200, 160, 210)])
    occ[150:160, 200:210] = arena.occupancy[150:160, 200:210]
    assert_warm_equals_cold(r.solve(), occ, [ARENA_GOAL])


def test_move_goal(arena):
    r = hbvp.Replanner(arena, [ARENA_GOAL])
    r.move_goal([(190, 268)])
    s = r.solve()
    assert s.field[190, 268] == 0.0 and s.field[ARENA_GOAL] < 0
    assert_warm_equals_cold(s, arena.occupancy, [(190, 268)])
    assert r.solve() is not s  # nothing pending: the current solution again
    np.testing.assert_array_equal(r.solve().field, s.field)


def test_replanner_errors_change_nothing(arena):
    r = hbvp.Replanner(arena, [ARENA_GOAL])
    before = r.solution.field.copy()
    with pytest.raises(ValueError, match="rectangle"):
        r.set_obstacles([(0, 0, 500, 5)])
    with pytest.raises(ValueError, match="rectangle"):
        r.set_obstacles([(5, 5, 5, 9)])
    with pytest.raises(TypeError):
        r.set_obstacles(np.zeros((3, 3), dtype=bool))
    with pytest.raises(ValueError, match="inside an obstacle"):
        r.move_goal([(0, 0)])
    r.set_obstacles([(ARENA_GOAL[0], ARENA_GOAL[1], ARENA_GOAL[0] + 1, ARENA_GOAL[1] + 1)])
    with pytest.raises(ValueError, match="no goal"):
        r.solve()
    np.testing.assert_array_equal(r.solution.field, before)
    r.set_free([(ARENA_GOAL[0], ARENA_GOAL[1], ARENA_GOAL[0] + 1, ARENA_GOAL[1] + 1)])
    with pytest.raises(ValueError, match="no goal"):  # the failed edits are still pending
        r.solve()


def test_move_goal_is_checked_against_pending_edits(arena):
    r = hbvp.Replanner(arena, [ARENA_GOAL])
    r.set_obstacles([(180, 260, 200, 280)])
    with pytest.raises(ValueError, match=r"goal \(190, 268\) is inside an obstacle"):
        r.move_goal([(190, 268)])
    r.set_free([(185, 265, 195, 270)])
    r.move_goal([(190, 268)])
    s = r.solve()
    assert s.field[190, 268] == 0.0 and r.last_step["warm"] is not None
