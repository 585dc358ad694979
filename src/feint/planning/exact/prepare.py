"""The set-up both exact drivers share, before their solver runs: the ``write_model`` file
checked, the run's deadlines, the graph, the routing data, the warm start (``warm_start``)
and the farthest-element bound."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from feint.core import clock
from feint.core.graph import EnvironmentGraph, build_graph
from feint.core.params import Objective, WarmStart
from feint.core.scenario import Scenario
from feint.planning.exact.budget import deadlines
from feint.planning.exact.incumbent import ShortestPaths, farthest_element_bound, routing_start
from feint.planning.exact.model_files import check_model_file
from feint.planning.exact.models.routing import RoutingData, routing_data
from feint.planning.exact.warm_start import (
    Start,
    canonical_start,
    start_arcs,
    start_fits,
    start_holds,
    warm_start,
)


@dataclass(frozen=True)
class ExactSetup:
    """What a driver starts from: the clock, the routing deadline and the end of the run
    (``inf`` without a limit), the graph, the warm start (or None), the routing data, the
    farthest-element bound (or None: :func:`~.incumbent.farthest_element_bound`) and the
    seconds the warm start took."""

    started: float
    deadline: float
    end: float
    graph: EnvironmentGraph
    start: Start | None
    data: RoutingData
    floor: float | None
    start_s: float


def prepare(
    scenario: Scenario,
    *,
    method: str,
    formats: tuple[str, ...],
    objective: Objective,
    time_limit: float | None,
    warm_start_kind: WarmStart,
    seed: int,
    workers: int | None,
    graph: EnvironmentGraph | None,
    write_model: str | Path | None,
) -> ExactSetup:
    """The shared set-up; ``write_model`` is checked first, before any work. The routing
    warm start searches for a share of the routing time (:data:`~.incumbent.SEARCH_SHARE`);
    the randomized one widens the arc set to hold its walks."""
    t0 = clock.now()
    if write_model is not None:
        check_model_file(write_model, formats, method)
    deadline, end = deadlines(t0, time_limit)
    graph = graph if graph is not None else build_graph(scenario)
    d = routing_data(scenario, graph)
    start: Start | None = None
    if warm_start_kind == "randomized":
        start = warm_start(scenario, graph, seed=seed, time_limit=time_limit, workers=workers)
        d = routing_data(scenario, graph, start_arcs(start))
    # over the model's arcs (widened by a randomized start): valid for every plan they carry
    floor = (
        farthest_element_bound(scenario, d, ShortestPaths.of(d, graph), objective)
        if d.arcs
        else None
    )
    if warm_start_kind == "routing" and d.arcs:
        budget = None if time_limit is None else deadline - clock.now()
        start = routing_start(scenario, graph, d, objective, budget, floor)
    if start is not None and not (start_fits(d, start) and start_holds(scenario, start, graph)):
        start = None
    if start is not None:
        start = canonical_start(d, start, objective)
    start_s = clock.now() - t0
    return ExactSetup(t0, deadline, end, graph, start, d, floor, start_s)
