"""Shared helpers of the hbvp pytest suite. ctest sets PYTHONPATH to the build's package and
HBVP_CLI, HBVP_DATA_DIR and HBVP_SHARED_DIR; run by hand, they default to the Release build."""
import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
CLI = os.environ.get("HBVP_CLI", str(ROOT / "build/test/apps/hbvp"))
DATA = pathlib.Path(os.environ.get("HBVP_DATA_DIR", ROOT / "data"))
SHARED = pathlib.Path(os.environ.get("HBVP_SHARED_DIR", ROOT.parent / "shared"))
ARENA = DATA / "maps/arena2.map"
ARENA_GOAL = (112, 1)  # (row, col): the CLI's --goal 1,112


def run_cli(*args):
    """Runs the hbvp CLI; returns (exit code, stdout, stderr)."""
    p = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True, timeout=300)
    return p.returncode, p.stdout, p.stderr


def cli_json(*args):
    code, out, err = run_cli(*args, "--json")
    assert code == 0, err
    return json.loads(out)


def random_map(n, density, seed):
    """An n x n map of single-cell obstacles with a free goal in the middle."""
    rng = np.random.default_rng(seed)
    occ = rng.random((n, n)) < density
    occ[n // 2, n // 2] = False
    return occ, (n // 2, n // 2)


def without_times(d):
    """A solve dict without its wall-clock figures (they differ between two runs)."""
    d = dict(d)
    for k in ("time_ms", "setup_ms"):
        d.pop(k, None)
    d["attempts"] = [{k: v for k, v in a.items() if k != "time_ms"} for a in d["attempts"]]
    d["per_level"] = [{k: v for k, v in l.items() if k != "time_ms"} for l in d["per_level"]]
    d.pop("threads", None)
    return d


@pytest.fixture(scope="session")
def arena():
    import hbvp
    return hbvp.read_map(ARENA)
