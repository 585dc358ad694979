"""What player two sees (thesis §3.2, Assumptions 2 and 5): the observations each pure strategy
can yield and their likelihood P(O | s), each flown edge — each pass, when ordered or timed —
seen independently with probability q."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import scipy.sparse as sp

from feint.planning.game.flights import Strategy
from feint.planning.game.routes import RouteSet, bits, submasks

#: An observation: the bit mask of the seen edges, or the seen passes in order.
ObservationKey = int | tuple[Any, ...]


def likelihood(
    strategies: Sequence[Strategy], q: float
) -> tuple[sp.csc_array, list[ObservationKey]]:
    """P(O | s) for every strategy s and every observation O it can yield: each flown edge (each
    pass, when ordered) seen independently with probability q. Observations are keyed by the
    bit mask of the seen edges, or by the seen passes ``(time, edge, direction)`` when ordered.

    Returns
    -------
    (scipy.sparse.csc_array, list of ObservationKey)
        The likelihood, shape (observations, strategies), each column summing to one, and the
        key of each row.
    """
    index: dict[ObservationKey, int] = {}
    rows: list[int] = []
    cols: list[int] = []
    vals: list[float] = []
    for s, st in enumerate(strategies):
        # what can be seen of the strategy, one independent sighting each
        atoms: list[Any]
        if st.walk is not None:
            atoms = list(st.walk.passes)
        elif st.passes is not None:
            atoms = [(i, *p) for i, p in enumerate(st.passes)]
        else:
            atoms = bits(st.mask)
        k = len(atoms)
        for sub in [(1 << k) - 1] if q >= 1.0 else submasks((1 << k) - 1):
            at = bits(sub)
            key: ObservationKey = (
                sum(1 << atoms[i] for i in at)
                if st.walk is None and st.passes is None
                else tuple(atoms[i] for i in at)
            )
            rows.append(index.setdefault(key, len(index)))
            cols.append(s)
            vals.append(q ** len(at) * (1.0 - q) ** (k - len(at)))
    mat = sp.csc_array((vals, (rows, cols)), shape=(len(index), len(strategies)))
    keys = sorted(index, key=index.__getitem__)
    return mat, keys


def observed_labels(rs: RouteSet, key: ObservationKey) -> tuple[str, ...]:
    """An observation in words: the seen edges as ``u-v``, or the seen passes as
    ``time:u-v``."""
    if isinstance(key, int):
        return tuple(rs.edge_name(e) for e in bits(key))
    if key and isinstance(key[0][0], float):
        return tuple(rs.pass_label(t, e, d) for t, e, d in key)
    return tuple(f"{t}:{rs.edge_name(e, d)}" for t, e, d in key)


__all__ = ["ObservationKey", "likelihood", "observed_labels"]
