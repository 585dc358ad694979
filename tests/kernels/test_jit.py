"""The pure twin of the spacing kernels (feint._kernels._jit) gives the compiled kernels' answers
bit for bit: on the golden plans, and on random plans with crossings, overlaps, waits, exempt
points and spacing broken."""

from __future__ import annotations

import inspect
import math
from concurrent.futures import ThreadPoolExecutor
from functools import cache
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from numba.core.dispatcher import Dispatcher

from feint._kernels import spacing
from feint._kernels._jit import njit, pure_twin, twin_name
from feint.core.arrays import plan_arrays
from feint.core.graph import build_graph
from feint.core.plan import read_plan
from feint.core.scenario import load_scenario

GOLDEN = Path(__file__).parents[1] / "golden"
TWIN = pure_twin("feint._kernels.spacing")

Args = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]


def exact(value: Any) -> Any:
    """``value`` with every float as its hex form, so that == is bit-for-bit equality."""
    if isinstance(value, (list, tuple)):
        return [exact(v) for v in value]
    if isinstance(value, (float, np.floating)):
        return float(value).hex()
    return int(value)


def assert_same(args: Args, spacings: tuple[float, ...]) -> None:
    """Twin and compiled kernel agree on ``shared_offsets`` and on ``spacing_conflicts`` at each
    spacing."""
    x, y, arrive, depart, start, ex = args
    offsets = spacing.shared_offsets(*args)
    assert exact(TWIN.shared_offsets(*args)) == exact(offsets)
    for dt in spacings:
        got = TWIN.spacing_conflicts(x, y, arrive, depart, start, dt, ex)
        assert exact(got) == exact(spacing.spacing_conflicts(x, y, arrive, depart, start, dt, ex))


@cache
def golden(name: str) -> Args:
    """The golden plan ``name`` on arrays, with its scenario's exempt points."""
    plan = read_plan(GOLDEN / f"{name}.json")
    graph = build_graph(load_scenario(plan.scenario))
    arr = plan_arrays(plan, graph)
    return arr.x, arr.y, arr.arrive, arr.depart, arr.start, graph.exempt_points()


@pytest.mark.parametrize("name", [p.stem for p in sorted(GOLDEN.glob("*.json"))])
def test_the_twin_agrees_on_the_golden_plans(name: str) -> None:
    """Every golden plan, its own agents against each other; at spacings that break it too."""
    assert_same(golden(name), (0.0, 1.0, 60.0, 1e4))


def test_the_twin_agrees_on_a_plan_against_its_own_copy() -> None:
    """The urban golden plan with its first agent flown again a little later: every piece
    overlaps its copy, and the spacing is broken all along the route."""
    x, y, arrive, depart, start, ex = golden("anneal-urban")
    n = int(start[1])
    twice = np.array([0, n, 2 * n])
    both = (np.r_[x[:n], x[:n]], np.r_[y[:n], y[:n]], np.r_[arrive[:n], arrive[:n] + 7.5])
    args = (*both, np.r_[depart[:n], depart[:n] + 7.5], twice, ex)
    assert_same(args, (0.0, 5.0, 60.0))
    assert spacing.spacing_conflicts(*args[:5], 60.0, ex)[1], "the copy breaks the spacing"


def random_plan(rng: np.random.Generator, lattice: bool) -> Args:
    """Two to four agents; on a 4 x 4 lattice of 100 m (shared nodes, collinear overlaps, moves
    flown both ways) or at random positions in a square (crossings at odd angles); waits at
    some waypoints, the exempt points at nodes the agents fly through, and now and then times
    that go backwards."""
    n_agents = int(rng.integers(2, 5))
    counts = rng.integers(2, 8, n_agents)
    n = int(counts.sum())
    if lattice:
        x = rng.integers(0, 4, n) * 100.0
        y = rng.integers(0, 4, n) * 100.0
    else:
        x = rng.uniform(0, 300, n)
        y = rng.uniform(0, 300, n)
    start = np.r_[0, np.cumsum(counts)]
    arrive = np.empty(n)
    depart = np.empty(n)
    for a in range(n_agents):
        t = rng.uniform(0, 60)
        for i in range(start[a], start[a + 1]):
            if i > start[a]:
                t += math.dist((x[i - 1], y[i - 1]), (x[i], y[i])) / 10.0
            arrive[i] = t
            t += rng.choice([0.0, 0.0, 5.0, rng.uniform(0, 30)])
            depart[i] = t
    if rng.random() < 0.1:
        rng.shuffle(arrive)
    picks = rng.integers(0, n, 2)
    ex = np.column_stack([x[picks], y[picks]])
    return x, y, arrive, depart, start, ex


@pytest.mark.parametrize("lattice", [True, False])
def test_the_twin_agrees_on_random_plans(lattice: bool) -> None:
    rng = np.random.default_rng(29 + lattice)
    broken = 0
    for _ in range(150):
        args = random_plan(rng, lattice)
        assert_same(args, (0.0, 2.0, 30.0))
        broken += bool(spacing.spacing_conflicts(*args[:5], 30.0, args[5])[1])
    assert broken > 20, "the random plans break the spacing often enough to compare conflicts"


def test_the_twin_is_plain_python_and_loaded_once() -> None:
    """The twin's functions are the plain Python functions of the same source, the compiled
    module's are numba dispatchers; from many threads at once, the twin is one module object."""
    assert TWIN.__name__ == twin_name("feint._kernels.spacing") != spacing.__name__
    assert TWIN.__file__ == spacing.__file__
    assert inspect.isfunction(TWIN.piece_offsets) and inspect.isfunction(TWIN.spacing_conflicts)
    assert isinstance(spacing.piece_offsets, Dispatcher)
    with ThreadPoolExecutor(8) as pool:
        got = set(map(id, pool.map(pure_twin, ["feint._kernels.spacing"] * 32)))
    assert got == {id(TWIN)}


def test_njit_outside_a_twin_is_numba() -> None:
    """Bare, with options or with a signature, outside a twin the decorator compiles."""

    def twice(v: float) -> float:
        return 2.0 * v

    for fn in (njit(twice), njit(cache=False, nogil=True)(twice), njit("f8(f8)")(twice)):
        assert isinstance(fn, Dispatcher) and fn(1.5) == 3.0
