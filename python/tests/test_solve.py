"""Solves: the field is the discrete BVP's solution, the report is the CLI's, every thread
count gives the same bits, anytime levels arrive coarsest first, and Ctrl-C stops a solve."""
import os
import signal
import threading
import time

import numpy as np
import pytest
import scipy.sparse
import scipy.sparse.linalg

import hbvp
from conftest import ARENA, ARENA_GOAL, cli_json, random_map, without_times


def direct_q(occ, goal, epsilon, direction):
    """q = 1 - p of eq. (2) by a sparse direct solve: q = 0 on obstacles and outside the map,
    1 at the goal, q_c = sum_nb w_nb q_nb at free cells."""
    h, w = occ.shape
    d_row, d_col = np.asarray(direction, float) / np.hypot(*direction)
    weights = {(0, -1): 0.25 - epsilon * d_col / 8, (0, 1): 0.25 + epsilon * d_col / 8,
               (-1, 0): 0.25 - epsilon * d_row / 8, (1, 0): 0.25 + epsilon * d_row / 8}
    index = -np.ones(occ.shape, dtype=int)
    free = [(r, c) for r in range(h) for c in range(w) if not occ[r, c] and (r, c) != goal]
    for k, rc in enumerate(free):
        index[rc] = k
    rows, cols, vals, rhs = [], [], [], np.zeros(len(free))
    for k, (r, c) in enumerate(free):
        rows.append(k), cols.append(k), vals.append(1.0)
        for (dr, dc), wt in weights.items():
            rr, cc = r + dr, c + dc
            if not (0 <= rr < h and 0 <= cc < w) or occ[rr, cc]:
                continue
            if (rr, cc) == goal:
                rhs[k] += wt
            else:
                rows.append(k), cols.append(index[rr, cc]), vals.append(-wt)
    a = scipy.sparse.csr_matrix((vals, (rows, cols)), shape=(len(free), len(free)))
    q = np.zeros(occ.shape)
    q[goal] = 1.0
    for k, v in enumerate(scipy.sparse.linalg.spsolve(a, rhs)):
        q[free[k]] = v
    return q


@pytest.mark.parametrize("seed", [1, 2, 3])
@pytest.mark.parametrize("epsilon", [0.0, 1.0])
def test_field_agrees_with_a_sparse_direct_solve(seed, epsilon):
    occ, goal = random_map(41, 0.2, seed)
    direction = (0.6, -0.8)
    s = hbvp.solve(occ, [goal], epsilon=epsilon, direction=direction)
    assert s.converged and s.report.max_relative_residual <= 1e-6
    q = direct_q(occ, goal, epsilon, direction)
    reached = q > 0
    assert np.array_equal(np.isfinite(s.field), reached)
    # A relative residual of 1e-6 per cell bounds the relative error by about the condition
    # of the problem; 1e-4 is generous for these small maps and still fails a wrong stencil.
    np.testing.assert_allclose(np.exp(s.field[reached]), q[reached], rtol=1e-4)


def test_direction_is_row_col():
    occ = np.zeros((21, 21), dtype=bool)
    goal = (10, 10)
    a = hbvp.solve(occ, [goal], epsilon=1.0, direction=(0.0, 1.0))
    q = direct_q(occ, goal, 1.0, (0.0, 1.0))
    np.testing.assert_allclose(np.exp(a.field), q, rtol=1e-4)
    assert a.field[10, 15] != pytest.approx(a.field[10, 5])  # the drift along the columns
    assert a.field[15, 10] == pytest.approx(a.field[5, 10], rel=1e-9)


def test_report_to_dict_is_the_clis_solve_object(arena):
    s = hbvp.solve(arena, [ARENA_GOAL], threads=1)
    cli = cli_json("plan", ARENA, "--goal", "1,112", "--threads", "1")["solve"]
    assert without_times(s.report.to_dict()) == without_times(cli)
    r = s.report
    assert r.method == "hbvp" and r.converged and r.reason == "converged"
    assert r.path == cli["path"] and r.iterations == cli["iterations"]
    assert r.max_relative_residual == cli["max_relative_residual"]
    assert r.threads == 1 and r.time_ms > 0 and r.levels >= 2
    assert [a["path"] for a in r.attempts] == [a["path"] for a in cli["attempts"]]
    assert len(r.history) == r.iterations
    assert r.box == (cli["box"]["y"], cli["box"]["x"], cli["box"]["height"], cli["box"]["width"])
    assert "converged" in r.brief() and "converged" in repr(s)


@pytest.mark.parametrize("method", ["sor", "gs", "gs-rb"])
def test_paper_methods_stop_as_the_clis(arena, method):
    s = hbvp.solve(arena, [ARENA_GOAL], method=method, threads=1)
    cli = cli_json("plan", ARENA, "--goal", "1,112", "--method", method, "--threads", "1")
    assert s.report.criterion == cli["solve"]["criterion"] == "update-max-norm"
    assert s.report.iterations == cli["solve"]["iterations"]


def test_every_thread_count_gives_the_same_bits(arena):
    fields = [hbvp.solve(arena, [ARENA_GOAL], threads=t).field for t in (1, 2, 3, 4)]
    for f in fields[1:]:
        assert f.tobytes() == fields[0].tobytes()


def test_python_threads_solve_at_once(arena):
    """Solves release the GIL: two Python threads at once give what each gives alone."""
    occ, goal = random_map(257, 0.1, 5)
    alone = [hbvp.solve(arena, [ARENA_GOAL], threads=1).field, hbvp.solve(occ, [goal]).field]
    out = [None, None]

    def work(i):
        out[i] = (hbvp.solve(arena, [ARENA_GOAL], threads=1) if i == 0
                  else hbvp.solve(occ, [goal], threads=1)).field

    ts = [threading.Thread(target=work, args=(i,)) for i in (0, 1)]
    [t.start() for t in ts]
    [t.join() for t in ts]
    assert all(a.tobytes() == b.tobytes() for a, b in zip(alone, out))


def test_anytime_levels_arrive_coarsest_first(arena):
    seen = []
    levels = hbvp.solve_anytime(arena, [ARENA_GOAL],
                                on_level=lambda lv, f, t: seen.append((lv, f.shape, t)))
    assert [lv for lv, _, _ in seen] == [s.level for s in levels] == sorted(
        [s.level for s in levels], reverse=True)
    assert levels[-1].level == 0 and levels[-1].shape == arena.shape
    assert all(a[2] <= b[2] for a, b in zip(seen, seen[1:]))
    for (lv, shape, t), s in zip(seen, levels):
        assert shape == s.shape and s.scale == 2 ** lv and s.ready_ms == t and s.converged
    fine = hbvp.solve(arena, [ARENA_GOAL])
    assert np.array_equal(levels[-1].field, fine.field)


def test_anytime_callback_errors_propagate(arena):
    def boom(level, field, ready_ms):
        raise RuntimeError(f"stop at level {level}")

    with pytest.raises(RuntimeError, match="stop at level"):
        hbvp.solve_anytime(arena, [ARENA_GOAL], on_level=boom)
    with pytest.raises(TypeError, match="on_level"):
        hbvp.solve_anytime(arena, [ARENA_GOAL], on_level=3)


def test_ctrl_c_interrupts_a_long_solve():
    occ, goal = random_map(1025, 0.05, 1)
    # Ctrl-C as the terminal sends it: SIGINT to the process, from another thread.
    threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
    t0 = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        hbvp.solve(occ, [goal], method="gs", tolerance=1e-12, time_limit=60)
    # A behaviour bound, not a speed target: without the poll the solve runs for 60 s.
    assert time.monotonic() - t0 < 10


def test_a_solve_that_stops_short_says_so(arena):
    s = hbvp.solve(arena, [ARENA_GOAL], method="gs", tolerance=1e-9, max_iterations=3)
    assert not s.converged and s.report.reason == "iteration-limit"
    with pytest.raises(hbvp.Error, match="not converge"):
        s.trace((190, 268))
