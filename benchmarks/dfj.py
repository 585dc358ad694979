"""The textbook baseline of ``bench_scale.py``: a plain symmetric DFJ loop on highspy for one
agent's tour of every node (binary edge variables, degree 2, subtour rows on the components
of each integer solution, re-solve until one component)."""

from __future__ import annotations

import highspy
import networkx as nx
import numpy as np


def dfj_tour(xy: np.ndarray, time_limit: float = 600.0) -> tuple[float, int]:
    """(optimal tour length, MIP solves) over the complete graph of the points ``xy``."""
    n = len(xy)
    edges = [(i, j) for i in range(n) for j in range(i + 1, n)]
    h = highspy.Highs()
    h.setOptionValue("output_flag", False)
    h.setOptionValue("time_limit", time_limit)
    inf = highspy.kHighsInf
    cost = [float(np.hypot(*(xy[i] - xy[j]))) for i, j in edges]
    for c in cost:
        h.addVar(0.0, 1.0)
        h.changeColCost(h.getNumCol() - 1, c)
    h.changeColsIntegrality(len(edges), np.arange(len(edges)), np.ones(len(edges), dtype=np.uint8))
    at: list[list[int]] = [[] for _ in range(n)]
    for q, (i, j) in enumerate(edges):
        at[i].append(q)
        at[j].append(q)
    for i in range(n):
        h.addRow(2.0, 2.0, len(at[i]), np.array(at[i]), np.ones(len(at[i])))
    solves = 0
    while True:
        h.run()
        solves += 1
        x = h.getSolution().col_value
        g = nx.Graph([edges[q] for q in range(len(edges)) if x[q] > 0.5])
        comps = list(nx.connected_components(g))
        if len(comps) == 1:
            return float(h.getInfo().objective_function_value), solves
        for comp in comps:
            cut = [q for q, (i, j) in enumerate(edges) if (i in comp) != (j in comp)]
            h.addRow(2.0, inf, len(cut), np.array(cut), np.ones(len(cut)))
