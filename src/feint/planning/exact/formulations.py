"""The two formulations of Model 2.2 the MILP driver runs (``formulation``), behind one
interface: build the model, read the routes of a solution, separate its cuts, and
turn a warm start into variable values.

* :class:`Directed` — :mod:`feint.planning.exact.models.routing`: binary arcs, cutsets x_k(δ⁻(S)) ≥
  y_ik;
* :class:`Undirected` — :mod:`feint.planning.exact.models.undirected`: edge multiplicities with
  parity, cutsets x_k(δ(S)) ≥ 2 y_ik and Σ_k x_k(δ(S)) ≥ 2 around required nodes.
"""

from __future__ import annotations

import itertools
from collections import Counter
from typing import Any, Protocol

from feint.planning.exact import separation
from feint.planning.exact.models import routing, undirected
from feint.planning.exact.models.routing import Objective, RoutingData, Subtours
from feint.planning.exact.models.undirected import EdgeData
from feint.planning.exact.walks import Routes, walks_from_arcs
from feint.planning.exact.warm_start import start_values_of


class Formulation(Protocol):
    name: str
    d: RoutingData
    #: Whether the driver runs the root loop of fractional cuts before the MIP.
    lp_rounds: bool

    def build(self, objective: Objective, subtours: Subtours, floor: float | None) -> Any: ...

    def routes(self, m: Any) -> Routes: ...

    def separate_fractional(self, m: Any) -> int: ...

    def seed_cuts(self, m: Any) -> int: ...

    def separate_integer(self, m: Any, routes: Routes) -> int: ...

    def start_values(
        self, m: Any, walks: list[list[int]], loiters: list[set[int]], objective: Objective
    ) -> list[tuple[Any, float]] | None: ...

    def sum_model(self, objective: Objective, subtours: Subtours) -> Any: ...

    def add_sum_bound(self, m: Any, objective: Objective, bound: float, cuts: Any) -> None: ...


def _loiter_values(
    m: Any, d: RoutingData, walks: list[list[int]], loiters: list[set[int]], objective: Objective
) -> list[tuple[Any, float]]:
    """z_vk of the start, and w at the largest agent's value (where the model has w)."""
    values = [(m.z[v, k], float(v in loiters[k])) for k in d.agents for v, _ in d.areas]
    if m.component("w") is None:
        return values
    return [*values, (m.w, max(start_values_of(d, (walks, loiters), objective)))]


def _visits_ok(d: RoutingData, k: int, walk: list[int], objective: Objective) -> bool:
    """Whether agent k's walk visits no node more often than the model allows."""
    visits = Counter(walk[:-1] if not d.path(k) else walk)
    caps = routing.visit_caps(d, objective)
    return all(c <= caps[i] for i, c in visits.items())


class Directed:
    """The directed Model 2.2 of :mod:`feint.planning.exact.models.routing`."""

    name = "directed"
    lp_rounds = True

    def __init__(self, d: RoutingData) -> None:
        self.d = d

    def build(self, objective: Objective, subtours: Subtours, floor: float | None) -> Any:
        m = routing.build_routing_model(self.d, objective, subtours)
        if floor is not None and m.component("w") is not None:
            m.w.setlb(floor)
        return m

    def routes(self, m: Any) -> Routes:
        d = self.d
        x = dict(m.x.items())  # no index validation per lookup
        chosen = [[(i, j) for i, j in d.arcs if (x[i, j, k].value or 0) > 0.5] for k in d.agents]
        loiters = [{v for v, _ in d.areas if (m.z[v, k].value or 0) > 0.5} for k in d.agents]
        return walks_from_arcs(_starts(d), _ends(d), chosen, loiters)

    def separate_fractional(self, m: Any) -> int:
        return separation.separate_fractional(m, self.d)

    def seed_cuts(self, m: Any) -> int:
        return separation.seed_component_cuts(m, self.d)

    def separate_integer(self, m: Any, routes: Routes) -> int:
        return separation.separate_integer(m, self.d, routes)

    def start_values(
        self, m: Any, walks: list[list[int]], loiters: list[set[int]], objective: Objective
    ) -> list[tuple[Any, float]] | None:
        d = self.d
        arcs = set(d.arcs)
        values: list[tuple[Any, float]] = []
        for k in d.agents:
            walk = walks[k]
            steps = list(itertools.pairwise(walk))
            used = set(steps)
            if len(used) != len(steps) or not used <= arcs or not _visits_ok(d, k, walk, objective):
                return None
            values += [(m.x[i, j, k], float((i, j) in used)) for i, j in d.arcs]
            values += [(m.y[i, k], float(i in walk)) for i in range(d.n)]
        return values + _loiter_values(m, d, walks, loiters, objective)

    def sum_model(self, objective: Objective, subtours: Subtours) -> Any:
        ms = routing.build_routing_model(self.d, objective, subtours)
        routing.define_sum_objective(ms, self.d, objective)
        return ms

    def add_sum_bound(self, m: Any, objective: Objective, bound: float, ms: Any) -> None:
        found = {(inside, rhs) for _, inside, rhs in ms.cut_log}
        for inside, rhs in found:
            for k in self.d.agents:
                if self.d.start(k) not in inside:  # the cut holds for an agent launched outside
                    routing.add_connectivity_cut(m, self.d, k, inside, rhs)
        routing.add_sum_bound(m, self.d, objective, bound)


class Undirected:
    """The undirected Model 2.2 of :mod:`feint.planning.exact.models.undirected`."""

    name = "undirected"
    # Its LP relaxes parity, so fractional cutsets lift the bound little; the integer loop
    # alone (the textbook DFJ loop's) proves tours sooner (benchmarks/README.md, "Exact methods
    # at scale": one agent's tours, milp-undirected).
    lp_rounds = False

    def __init__(self, d: RoutingData) -> None:
        self.d = d
        self.e = EdgeData.of(d)

    def build(self, objective: Objective, subtours: Subtours, floor: float | None) -> Any:
        return undirected.build_undirected_model(self.e, objective, floor)

    def routes(self, m: Any) -> Routes:
        d = self.d
        chosen = [
            [
                a
                for a, x in zip(self.e.edges, undirected.x_vars(m, self.e, k), strict=True)
                for _ in range(round(x.value or 0))
            ]
            for k in d.agents
        ]
        loiters = [{v for v, _ in d.areas if (m.z[v, k].value or 0) > 0.5} for k in d.agents]
        return walks_from_arcs(_starts(d), _ends(d), chosen, loiters, directed=False)

    def separate_fractional(self, m: Any) -> int:
        return separation.separate_fractional_undirected(m, self.e)

    def seed_cuts(self, m: Any) -> int:
        return 0

    def separate_integer(self, m: Any, routes: Routes) -> int:
        return separation.separate_integer_undirected(m, self.e, routes)

    def start_values(
        self, m: Any, walks: list[list[int]], loiters: list[set[int]], objective: Objective
    ) -> list[tuple[Any, float]] | None:
        d, e = self.d, self.e
        edges = set(e.edges)
        values: list[tuple[Any, float]] = []
        for k in d.agents:
            walk = walks[k]
            mult = Counter((min(a, b), max(a, b)) for a, b in itertools.pairwise(walk) if a != b)
            if not set(mult) <= edges or max(mult.values(), default=0) > 2:
                return None
            if not _visits_ok(d, k, walk, objective):
                return None
            degree: Counter[int] = Counter()
            for (a, b), c in mult.items():
                degree[a] += c
                degree[b] += c
            xs = undirected.x_vars(m, e, k)
            values += [(x, float(mult.get(a, 0))) for a, x in zip(e.edges, xs, strict=True)]
            values += [
                (m.y[i, k], float(i in walk and (degree[i] > 0 or i in e.ends(k))))
                for i in range(d.n)
            ]
            values += [(m.p[i, k], float((degree[i] - e.odd(i, k)) // 2)) for i in range(d.n)]
        return values + _loiter_values(m, d, walks, loiters, objective)

    def sum_model(self, objective: Objective, subtours: Subtours) -> Any:
        ms = undirected.build_undirected_model(self.e, objective)
        undirected.define_sum_objective(ms, self.e, objective)
        return ms

    def add_sum_bound(self, m: Any, objective: Objective, bound: float, ms: Any) -> None:
        for k, inside, node in ms.cut_log:
            if k is None:
                undirected.add_required_cut(m, self.e, inside)
            else:
                for kk in self.d.agents:
                    if not inside & set(self.e.ends(kk)):  # its sites outside the cut
                        undirected.add_agent_cut(m, self.e, kk, inside, node)
        undirected.add_sum_bound(m, self.e, objective, bound)


def _starts(d: RoutingData) -> list[int]:
    return [d.start(k) for k in d.agents]


def _ends(d: RoutingData) -> list[int]:
    return [d.end(k) for k in d.agents]


def resolve(name: str, d: RoutingData, subtours: Subtours) -> str:
    """``formulation="auto"``: ``undirected`` for one agent over a complete arc set with lazy
    cuts, where it proves tours as fast as a textbook DFJ loop and the directed model does not
    (benchmarks/README.md, Exact methods at scale); ``directed`` otherwise, whose LP is the
    stronger on most street graphs and, with several agents, at least as strong on complete
    ones.
    Any other name is kept."""
    if name != "auto":
        return name
    one_tour = len(d.agents) == 1 and d.complete and subtours == "cuts"
    return "undirected" if one_tour else "directed"


def formulation(name: str, d: RoutingData) -> Formulation:
    return Undirected(d) if name == "undirected" else Directed(d)
