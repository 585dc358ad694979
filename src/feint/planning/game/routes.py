"""The routes R of a game and their edges E_R (thesis §3.2), with flights and observations as bit
masks over E_R."""

from __future__ import annotations

import itertools
from collections.abc import Iterator, Sequence
from dataclasses import dataclass

from feint.core.scenario import Scenario

#: A pass of an ordered flight: (edge index, direction), +1 along the edge's stored
#: orientation (:attr:`RouteSet.edges`), -1 against it.
Pass = tuple[int, int]


@dataclass(frozen=True)
class RouteSet:
    """The routes R of a scenario and their edges E_R.

    Attributes
    ----------
    names : tuple of str
        Route names in ``scenario.routes()`` order (``reference``, ``deception-1``, …).
    edges : tuple of (str, str)
        The distinct route edges, each in the orientation of the first route that has it.
    passes : tuple of tuple of Pass
        Per route, its edges in route order, oriented from the route's first node.
    """

    names: tuple[str, ...]
    edges: tuple[tuple[str, str], ...]
    passes: tuple[tuple[Pass, ...], ...]

    def edge_index(self, u: str, v: str) -> int | None:
        """The index of route edge {u, v} in :attr:`edges`, None if it is no route edge."""
        for e, (a, b) in enumerate(self.edges):
            if (a, b) in ((u, v), (v, u)):
                return e
        return None

    def mask_of_walks(self, walks: Sequence[Sequence[str]]) -> int:
        """The route edges the walks fly, as a bit mask."""
        out = 0
        for w in walks:
            for u, v in itertools.pairwise(w):
                e = self.edge_index(u, v)
                if e is not None:
                    out |= 1 << e
        return out

    def pass_label(self, t: float, e: int, direction: int) -> str:
        """A timed pass as ``time:u-v``."""
        return f"{t:g}:{self.edge_name(e, direction)}"

    def mask(self, r: int) -> int:
        """Route r's edges as a bit mask over :attr:`edges`."""
        return sum(1 << e for e, _ in self.passes[r])

    def edge_name(self, e: int, direction: int = 1) -> str:
        """Edge ``e`` as ``u-v``, in its stored orientation or (``direction`` -1) against it."""
        u, v = self.edges[e]
        return f"{u}-{v}" if direction > 0 else f"{v}-{u}"


def route_set(scenario: Scenario) -> RouteSet:
    """R and E_R of ``scenario`` (an edge shared by two routes is one edge).

    Examples
    --------
    >>> from feint.core.scenario import load_scenario
    >>> route_set(load_scenario("toy-game")).edges
    (('s', 'y'), ('y', 't'), ('s', 'z'), ('z', 't'))
    """
    index: dict[frozenset[str], int] = {}
    edges: list[tuple[str, str]] = []
    names, passes = [], []
    for name, nodes in scenario.routes():
        names.append(name)
        route: list[Pass] = []
        for u, v in itertools.pairwise(nodes):
            key = frozenset((u, v))
            if key not in index:
                index[key] = len(edges)
                edges.append((u, v))
            e = index[key]
            route.append((e, 1 if edges[e] == (u, v) else -1))
        passes.append(tuple(route))
    return RouteSet(tuple(names), tuple(edges), tuple(passes))


def bits(mask: int) -> list[int]:
    """The indices of the set bits of ``mask``, lowest first."""
    return [i for i in range(mask.bit_length()) if mask >> i & 1]


def submasks(mask: int) -> Iterator[int]:
    """Every subset of ``mask``, ``mask`` itself first and 0 last."""
    sub = mask
    while True:
        yield sub
        if sub == 0:
            return
        sub = (sub - 1) & mask


__all__ = ["Pass", "RouteSet", "bits", "route_set", "submasks"]
