"""Routing instances of the kind every routing code is benchmarked on, posed as Problem 1
(thesis §2.2): random uniform Euclidean points, every point but the depot an area of interest
with zero loiter, the depot the source and the target, speed 1, endurance unbounded, every
pair adjacent (no streets, no reference route). A TSP for one agent, a min–max multiple TSP
for several; ``far`` moves the last point far out, so that the farthest-element round trip
bounds the min–max optimum tightly.

>>> sc = euclidean_instance(20, agents=3, seed=1)
>>> len(sc.nodes), len(sc.areas_of_interest), sc.agent_count
(20, 19, 3)
"""

from __future__ import annotations

import numpy as np

from feint.core.scenario import FORMAT, Scenario, scenario_from_dict

#: Side of the square the points are drawn in, metres; the far point sits at (5 W, 5 W).
WIDTH = 1000.0


def euclidean_instance(n: int, *, agents: int = 1, seed: int = 0, far: bool = False) -> Scenario:
    """``n`` points uniform in a WIDTH-metre square (NumPy's default generator at ``seed``),
    coordinates rounded to the millimetre; point ``c0`` is the depot."""
    rng = np.random.default_rng(seed)
    xy = rng.uniform(0.0, WIDTH, (n, 2))
    if far:
        xy[n - 1] = (5 * WIDTH, 5 * WIDTH)
    name = f"euclid-{n}-{agents}-{seed}" + ("-far" if far else "")
    raw = {
        "format": FORMAT,
        "name": name,
        "description": f"{n} random uniform points, {agents} agents (Problem 1)",
        "nodes": {f"c{i}": [round(float(x), 3), round(float(y), 3)] for i, (x, y) in enumerate(xy)},
        "streets": [],
        "areas_of_interest": [{"node": f"c{i}", "loiter": 0} for i in range(1, n)],
        "source": "c0",
        "target": "c0",
        "agents": {"count": agents, "speed": 1, "endurance": 1e9},
        "spacing": 0,
        "adjacency_radius": None,
    }
    return scenario_from_dict(raw)


def corridor_instance(
    rows: int = 20,
    cols: int = 20,
    *,
    street: int = 20,
    agents: int = 2,
    spacing: float = 10.0,
    endurance: float = 600.0,
) -> Scenario:
    """A plain corridor: a ``rows`` × ``cols`` street grid 100 m apart (thesis §2.2's E1, E2
    within 150 m), its middle row's first ``street`` nodes a military street that is the
    reference route, no deception route and no area of interest; ``agents`` at 10 m/s with
    ``endurance`` seconds, ΔT ``spacing``. Every agent must fly the one street, so ΔT can be
    kept only by timing — the case Algorithm 3.1's reject-only step 5 cannot plan.

    >>> sc = corridor_instance()
    >>> len(sc.nodes), len(sc.reference_route), sc.agent_count
    (400, 20, 2)
    """
    if street > cols:
        raise ValueError(f"street of {street} nodes is longer than a row of {cols}")
    mid = rows // 2
    name_of = [[f"n{r}-{c}" for c in range(cols)] for r in range(rows)]
    nodes = {name_of[r][c]: [100.0 * c, 100.0 * r] for r in range(rows) for c in range(cols)}
    reference = name_of[mid][:street]
    streets: list[dict[str, object]] = [{"nodes": reference, "military": True}]
    for r in range(rows):
        rest = name_of[r][street - 1 :] if r == mid else name_of[r]
        if len(rest) > 1:
            streets.append({"nodes": rest})
    streets += [{"nodes": [name_of[r][c] for r in range(rows)]} for c in range(cols)]
    raw = {
        "format": FORMAT,
        "name": f"corridor-{rows}x{cols}-{agents}",
        "description": f"{rows}x{cols} grid, one military street of {street} nodes, no decoy",
        "nodes": nodes,
        "streets": streets,
        "reference": reference,
        "source": reference[0],
        "target": reference[-1],
        "agents": {"count": agents, "speed": 10, "endurance": endurance},
        "spacing": spacing,
        "adjacency_radius": 150,
    }
    return scenario_from_dict(raw)
