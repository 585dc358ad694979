"""The randomized method (thesis ch. 3): two generators of plans behind one dispatcher,
:func:`solve` — Algorithm 3.1 (§3.3.2) scored by eq. 3.1 (:mod:`.paths`) and the
disclosure-aware annealer that flies every route (:mod:`.anneal`), on what they share
(:mod:`.common`); :mod:`.oracle` is Algorithm 3.1 in plain Python, the tests' reference.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from feint.core.graph import EnvironmentGraph
    from feint.core.params import RandomizedSearchParams
    from feint.core.result import SolveResult
    from feint.core.scenario import Scenario
    from feint.planning.randomized.anneal import DeceptiveStats
    from feint.planning.randomized.paths import RandomizedStats


def solve(
    scenario: Scenario, params: RandomizedSearchParams, graph: EnvironmentGraph
) -> SolveResult[RandomizedStats] | SolveResult[DeceptiveStats]:
    """The ``randomized`` method of :data:`feint.planning.methods.METHODS`: with
    ``score="thesis"`` Algorithm 3.1 as the thesis wrote it
    (:func:`~feint.planning.randomized.paths.solve_randomized`), with ``score="disclosure"``
    (the default) the annealer that flies every route
    (:func:`~feint.planning.randomized.anneal.solve_deceptive`). Each generator is imported
    only when it runs."""
    kw = params.as_kwargs()
    if kw.pop("score") == "thesis":
        from feint.planning.randomized.paths import solve_randomized

        return solve_randomized(scenario, graph=graph, **kw)
    from feint.planning.randomized.anneal import solve_deceptive

    return solve_deceptive(scenario, graph=graph, **kw)
