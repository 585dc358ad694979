"""The set-up both exact drivers share, before their solver runs: the ``--write-model`` file
checked, the run's deadlines, the graph, the warm start and the routing data built on the arc
set (widened by the warm start's arcs)."""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path

from feint.graph import EnvironmentGraph, build_graph
from feint.models.routing import RoutingData, routing_data
from feint.scenario import Scenario
from feint.solvers.exact.budget import deadlines
from feint.solvers.exact.model_files import check_model_file
from feint.solvers.exact.warm_start import Start, start_arcs, warm_start


@dataclass(frozen=True)
class ExactSetup:
    """What a driver starts from: the clock, the routing deadline and the end of the run
    (``inf`` without a limit), the graph, the warm start (or None) and the routing data."""

    started: float
    deadline: float
    end: float
    graph: EnvironmentGraph
    start: Start | None
    data: RoutingData


def prepare(
    scenario: Scenario,
    *,
    method: str,
    formats: tuple[str, ...],
    time_limit: float | None,
    use_warm_start: bool,
    seed: int,
    workers: int | None,
    graph: EnvironmentGraph | None,
    write_model: str | Path | None,
) -> ExactSetup:
    """The shared set-up; ``write_model`` is checked first, before any work."""
    t0 = time.perf_counter()
    if write_model is not None:
        check_model_file(write_model, formats, method)
    deadline, end = deadlines(t0, time_limit)
    g = graph if graph is not None else build_graph(scenario)
    start = (
        warm_start(scenario, g, seed=seed, time_limit=time_limit, workers=workers)
        if use_warm_start
        else None
    )
    return ExactSetup(t0, deadline, end, g, start, routing_data(scenario, g, start_arcs(start)))
