"""Recursive value-function methods of thesis §2.3 — Algorithm 2.2 (band propagation) and
Algorithm 2.1 (wave propagation) — on the staged problem of :mod:`feint.planning.staged`.

Algorithm 2.2 (``band``): positions at step d range over the stages d − w … d + w (``band``
w), so with w ≥ 1 agents may move laterally and backwards (Fig 2-10). The default w = 0 keeps
each agent in the step's own stage, the setting of the thesis's Fig 2-13 example ("for each
stage … there are only two states"). The recursion keeps one value-to-go per agent, J^k, and
picks at every state the joint control minimising τ = max_k (c_k + J^k(s′)), then
J^k(s) = c_k + J^k(s*) — the listing of Algorithm 2.2 for N agents, where c_k is the move's
cost (Problem 2, ``objective`` ``cost``) or its airborne time (Problem 1, ``time``). Its value
max_k J^k(start) is not the min–max of the agents' totals (Fig 2-13), which
:func:`feint.planning.exhaustive.solve_exhaustive` computes.

Algorithm 2.1 (``wave``): positions within stage d only (a wave that cannot move backward or
laterally), and the agents' arrival times t_k, discretised in steps of ``time_step`` seconds
(rounded up, loiter included), in the state; endurance bounds them, and two agents at the same
node at a step must be at least ΔT apart (|t_A − t_B| ≥ ΔT, thesis §2.3). Both variants then go
through the temporal-spacing step (Model 2.3) for the full docs/formats.md §2 spacing.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

from feint.core import clock
from feint.core.errors import FeintError
from feint.core.graph import EnvironmentGraph, build_graph
from feint.core.params import Objective, RecursiveParams
from feint.core.report import Report
from feint.core.result import SolveResult
from feint.core.scenario import Scenario
from feint.planning.staged import (
    StagedProblem,
    StagedStats,
    check_agents,
    covered,
    first_visits,
    fresh,
    staged_problem,
    staged_result,
)


@dataclass(frozen=True)
class RecursionResult(Report):
    """What Algorithm 2.1 or 2.2 found.

    Attributes
    ----------
    feasible : bool
        Whether a staged walk set meets the constraints; the other fields but ``states`` are
        empty when not.
    walks : tuple of tuple of int
        Per agent, its node (index in the graph) at each step, source first, target last.
    loiters : tuple of frozenset of int
        Per agent, the areas of interest it loiters at (the first to reach each).
    value : float or None
        The recursion's value max_k J^k(start): the sum over the steps of the largest move's
        value (Fig 2-13), not the min–max of the agents' totals.
    stage_sum : float or None
        The same sum, read along the walks.
    per_agent : tuple of float or None
        J^k(start) of each agent.
    states : int
        The states the recursion evaluates.
    """

    feasible: bool
    walks: tuple[tuple[int, ...], ...] = ()
    loiters: tuple[frozenset[int], ...] = ()
    value: float | None = None
    stage_sum: float | None = None
    per_agent: tuple[float, ...] | None = None
    states: int = 0


def solve_band(
    scenario: Scenario,
    *,
    band: int = 0,
    objective: Objective = "cost",
    graph: EnvironmentGraph | None = None,
) -> RecursionResult:
    """Algorithm 2.2 (thesis §2.3) for N = 2 or 3 agents: band propagation over ``band``
    stages either side, minimising the sum over the steps of the largest move's cost
    (``cost``) or airborne time (``time``).

    Examples
    --------
    >>> from feint.core.scenario import load_scenario
    >>> res = solve_band(load_scenario("fig-2-13"))
    >>> res.value, res.per_agent
    (100.0, (100.0, 2.0))
    """
    graph = graph if graph is not None else build_graph(scenario)
    p = staged_problem(scenario, graph, band)
    n_ag = len(scenario.agents)
    n_mask = 1 << len(p.area_bit)
    states = sum(len(b) ** n_ag for b in p.bands) * n_mask
    check_agents(n_ag, states, "Algorithm 2.2")
    J, policy = _band_tables(p, n_ag, objective)
    start_mask = p.bits([graph.source])
    start = (0,) * n_ag + (start_mask,)
    per_agent = tuple(float(J[k][start]) for k in range(n_ag))
    value = max(per_agent)
    if not math.isfinite(value):
        return RecursionResult(False, states=states)
    walks, stage_sum = _band_walks(p, policy, n_ag, start_mask, objective)
    return RecursionResult(
        True,
        walks,
        tuple(map(frozenset, first_visits(p, walks))),
        value,
        stage_sum,
        per_agent,
        states,
    )


def _band_tables(
    p: StagedProblem, n_ag: int, objective: Objective
) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """The backward pass: J[k] at the first step, of shape (P_0,)*N + (n_mask,), and per step
    the policy (the flat index of the next joint position, per state)."""
    n_mask = 1 << len(p.area_bit)
    steps = len(p.bands)
    J = [np.full((1,) * n_ag + (n_mask,), np.inf) for _ in range(n_ag)]
    for k in range(n_ag):
        J[k][(0,) * n_ag + (p.full_mask,)] = 0.0
    policy: list[np.ndarray] = [np.empty(0, dtype=np.int64)] * steps
    moves = p.moves(objective)
    gain = p.area_loiter(objective) if objective == "time" else None
    for d in range(steps - 2, -1, -1):
        J, policy[d] = _band_step(p, d, J, n_ag, moves, gain)
    return J, policy


def _band_step(
    p: StagedProblem,
    d: int,
    J: list[np.ndarray],
    n_ag: int,
    moves: np.ndarray,
    gain: np.ndarray | None,
) -> tuple[list[np.ndarray], np.ndarray]:
    """One step d of Algorithm 2.2's backward pass, every mask at once: J^k at step d from
    J^k at step d + 1, and the step's policy."""
    n_mask = 1 << len(p.area_bit)
    masks = np.arange(n_mask)
    cur = np.array(p.bands[d])
    nxt = np.array(p.bands[d + 1])
    pc, pn = len(cur), len(nxt)
    nb = np.array([p.bits([n]) for n in nxt])
    # joint next positions, flattened: idx -> (q_1..q_N)
    grids = np.meshgrid(*[np.arange(pn)] * n_ag, indexing="ij")
    qs = [gq.ravel() for gq in grids]
    next_bits = np.zeros_like(qs[0])
    for q in qs:
        next_bits |= nb[q]
    # all masks at once: m' = m | bits of the next positions
    m_next = masks[:, None] | next_bits[None, :]  # (n_mask, joint)
    idx = (*tuple(q[None, :] for q in qs), m_next)
    later = [J[k][idx] for k in range(n_ag)]
    if gain is not None:
        later = [j + g for j, g in zip(later, _loiter_gains(p, nxt, qs, masks, gain), strict=True)]
    new_J = [np.full((pc,) * n_ag + (n_mask,), np.inf) for _ in range(n_ag)]
    pol = np.full((pc,) * n_ag + (n_mask,), -1, dtype=np.int64)
    for cur_pos in itertools.product(range(pc), repeat=n_ag):
        cur_nodes = [cur[c] for c in cur_pos]
        ok = np.ones(qs[0].shape, dtype=bool)
        if p.required[d]:
            ok = np.zeros(qs[0].shape, dtype=bool)
            for k in range(n_ag):
                ok |= covered(p, d, np.full(qs[k].shape, cur_nodes[k]), nxt[qs[k]])
        to_go = [later[k] + moves[cur_nodes[k], nxt[qs[k]]][None, :] for k in range(n_ag)]
        tau = np.maximum.reduce(to_go) if n_ag > 1 else to_go[0]
        tau = np.where(ok[None, :], tau, np.inf)
        best = np.argmin(tau, axis=1)
        best_tau = tau[masks, best]
        for k in range(n_ag):
            new_J[k][cur_pos] = np.where(np.isfinite(best_tau), to_go[k][masks, best], np.inf)
        pol[cur_pos] = np.where(np.isfinite(best_tau), best, -1)
    return new_J, pol


def _loiter_gains(
    p: StagedProblem, nxt: np.ndarray, qs: list[np.ndarray], masks: np.ndarray, gain: np.ndarray
) -> list[np.ndarray]:
    """Per agent, of shape (n_mask, joint): the loiter it adds by reaching an area of interest
    first — not visited in the mask, and no lower-numbered agent reaching it at this step."""
    bit = np.array([p.area_bit.get(int(n), 0) for n in nxt])
    out = []
    for k, q in enumerate(qs):
        first = np.ones(q.shape, dtype=bool)
        for j in range(k):
            first &= qs[j] != q
        new = ((masks[:, None] >> bit[q][None, :]) & 1) == 0
        out.append(np.where(new & first[None, :], gain[nxt[q]][None, :], 0.0))
    return out


def _band_walks(
    p: StagedProblem,
    policy: list[np.ndarray],
    n_ag: int,
    start_mask: int,
    objective: Objective,
) -> tuple[tuple[tuple[int, ...], ...], float]:
    """The forward read-out of Algorithm 2.2's policy: the walks, and the sum over the steps
    of the largest move's value."""
    moves = p.moves(objective)
    gain = p.area_loiter(objective)
    pos = (0,) * n_ag
    mask = start_mask
    walks = [[p.graph.source] for _ in range(n_ag)]
    stage_sum = 0.0
    for d in range(len(p.bands) - 1):
        choice = int(policy[d][(*pos, mask)])
        pn = len(p.bands[d + 1])
        nxt_pos = tuple(int(x) for x in np.unravel_index(choice, (pn,) * n_ag))
        step = []
        for k in range(n_ag):
            a, b = walks[k][-1], p.bands[d + 1][nxt_pos[k]]
            value = float(moves[a, b])
            first = b not in [walks[j][-1] for j in range(k)]
            if objective == "time" and first and bool(fresh(p, b, np.array([mask]))[0]):
                value += float(gain[b])
            step.append(value)
            walks[k].append(b)
        stage_sum += max(step)
        mask |= p.bits([walks[k][-1] for k in range(n_ag)])
        pos = nxt_pos
    return tuple(tuple(w) for w in walks), stage_sum


@dataclass(frozen=True)
class _Wave:
    """Algorithm 2.1's fixed data: the staged problem, the time bins and the spacing in bins,
    and the move values of the objective."""

    p: StagedProblem
    time_step: float
    n_bins: int
    spacing_bins: int
    objective: Objective

    @property
    def masks(self) -> np.ndarray:
        return np.arange(1 << len(self.p.area_bit))


def solve_wave(
    scenario: Scenario,
    *,
    time_step: float = 60.0,
    objective: Objective = "cost",
    graph: EnvironmentGraph | None = None,
) -> RecursionResult:
    """Algorithm 2.1 (thesis §2.3) for N = 2 agents: states (d, x_A, x_B, t_A, t_B, mask),
    arrival times in bins of ``time_step`` seconds within endurance, minimising the sum over
    the steps of the larger move's cost (``cost``) or airborne time (``time``)."""
    graph = graph if graph is not None else build_graph(scenario)
    p = staged_problem(scenario, graph, band=0)
    n_ag = len(scenario.agents)
    n_bins = math.floor(p.agent.endurance / time_step + 1e-9) + 1
    n_mask = 1 << len(p.area_bit)
    states = sum(len(b) ** n_ag for b in p.bands) * n_mask * n_bins**n_ag
    check_agents(n_ag, states, "Algorithm 2.1")
    if n_ag != 2:
        raise FeintError(
            "variant",
            f"the wave variant (Algorithm 2.1) is for 2 agents, got {n_ag} ({states:,} states); "
            "use variant band",
        )
    spacing_bins = math.ceil(scenario.spacing / time_step - 1e-9)
    w = _Wave(p, time_step, n_bins, spacing_bins, objective)
    # terminal: both at the target with every area visited
    J = [np.full((1, 1, n_bins, n_bins, n_mask), np.inf) for _ in range(2)]
    for k in range(2):
        J[k][0, 0, :, :, p.full_mask] = 0.0
    policies: list[np.ndarray] = [np.empty(0, dtype=np.int64)] * len(p.bands)
    for d in range(len(p.bands) - 2, -1, -1):
        J, policies[d] = _wave_step(w, d, J)
    m0 = p.bits([graph.source])
    per_agent = (float(J[0][0, 0, 0, 0, m0]), float(J[1][0, 0, 0, 0, m0]))
    value = max(per_agent)
    if not math.isfinite(value):
        return RecursionResult(False, states=states)
    walks, stage_sum = _wave_walks(w, policies, m0)
    loiters = tuple(map(frozenset, first_visits(p, walks)))
    return RecursionResult(True, walks, loiters, value, stage_sum, per_agent, states)


def _wave_step(w: _Wave, d: int, J: list[np.ndarray]) -> tuple[list[np.ndarray], np.ndarray]:
    """One step d of Algorithm 2.1's backward pass: J^A, J^B at step d and the policy (the
    flat index qa · P + qb of the next positions, per state)."""
    p, n_bins = w.p, w.n_bins
    n_mask = len(w.masks)
    cur = np.array(p.bands[d])
    nxt = np.array(p.bands[d + 1])
    pc, pn = len(cur), len(nxt)
    new_J = [np.full((pc, pc, n_bins, n_bins, n_mask), np.inf) for _ in range(2)]
    pol = np.full((pc, pc, n_bins, n_bins, n_mask), -1, dtype=np.int64)
    for a, b in itertools.product(range(pc), repeat=2):
        best_tau = np.full((n_bins, n_bins, n_mask), np.inf)
        best_ja = np.full_like(best_tau, np.inf)
        best_jb = np.full_like(best_tau, np.inf)
        best_idx = np.full(best_tau.shape, -1, dtype=np.int64)
        for qa, qb in itertools.product(range(pn), repeat=2):
            move = _wave_move(w, d, J, (int(cur[a]), int(cur[b])), (qa, qb), nxt)
            if move is None:
                continue
            tau, ja, jb = move
            better = tau < best_tau
            best_tau = np.where(better, tau, best_tau)
            best_ja = np.where(better, ja, best_ja)
            best_jb = np.where(better, jb, best_jb)
            best_idx = np.where(better, qa * pn + qb, best_idx)
        new_J[0][a, b] = best_ja
        new_J[1][a, b] = best_jb
        pol[a, b] = best_idx
    return new_J, pol


def _wave_move(
    w: _Wave,
    d: int,
    J: list[np.ndarray],
    here: tuple[int, int],
    q: tuple[int, int],
    nxt: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """τ, J^A and J^B of the joint move from ``here`` (x_A, x_B) to the next positions ``q``
    at every (t_A, t_B, mask), of shape (bins, bins, masks); None when the move flies no
    required edge of the transition."""
    p, masks, n_bins = w.p, w.masks, w.n_bins
    (xa, xb), (qa, qb) = here, q
    na, nb_ = int(nxt[qa]), int(nxt[qb])
    if p.required[d] and not (
        covered(p, d, np.array(xa), np.array(na)) or covered(p, d, np.array(xb), np.array(nb_))
    ):
        return None
    m_next = masks | p.bits([na, nb_])
    # loiter where an area is first reached (by agent A when both reach it)
    new_a = fresh(p, na, masks)
    new_b = fresh(p, nb_, masks) & ~(new_a & (na == nb_))
    da = p.graph.distance[xa, na] / p.agent.speed + p.loiter.get(na, 0.0) * new_a
    db = p.graph.distance[xb, nb_] / p.agent.speed + p.loiter.get(nb_, 0.0) * new_b
    ta = np.arange(n_bins)[:, None] + np.ceil(da / w.time_step - 1e-9).astype(np.int64)[None, :]
    tb = np.arange(n_bins)[:, None] + np.ceil(db / w.time_step - 1e-9).astype(np.int64)[None, :]
    ta_c = np.minimum(ta, n_bins - 1)
    tb_c = np.minimum(tb, n_bins - 1)
    if w.objective == "time":
        ca, cb = da[None, None, :], db[None, None, :]
    else:
        ca = 0.0 if xa == na else float(p.cost[xa, na])
        cb = 0.0 if xb == nb_ else float(p.cost[xb, nb_])
    # gather J at (qa, qb, ta, tb, m_next): shape (bins_a, bins_b, mask)
    ja = J[0][qa, qb][ta_c[:, None, :], tb_c[None, :, :], m_next[None, None, :]] + ca
    jb = J[1][qa, qb][ta_c[:, None, :], tb_c[None, :, :], m_next[None, None, :]] + cb
    valid = (ta < n_bins)[:, None, :] & (tb < n_bins)[None, :, :]
    if na == nb_ and w.spacing_bins > 0 and (na not in (p.graph.source, p.graph.target)):
        valid &= np.abs(ta[:, None, :] - tb[None, :, :]) >= w.spacing_bins
    return np.where(valid, np.maximum(ja, jb), np.inf), ja, jb


def _wave_walks(
    w: _Wave, policies: list[np.ndarray], m0: int
) -> tuple[tuple[tuple[int, ...], ...], float]:
    """The forward read-out of Algorithm 2.1's policy: the walks, and the sum over the steps
    of the larger move's value."""
    p = w.p
    moves = p.moves(w.objective)
    walks = [[p.graph.source], [p.graph.source]]
    pos, tt, mask = (0, 0), [0, 0], m0
    stage_sum = 0.0
    for d in range(len(p.bands) - 1):
        choice = int(policies[d][pos[0], pos[1], tt[0], tt[1], mask])
        pn = len(p.bands[d + 1])
        q = (choice // pn, choice % pn)
        nodes = [p.bands[d + 1][q[0]], p.bands[d + 1][q[1]]]
        fresh_a = bool(fresh(p, nodes[0], np.array([mask]))[0])
        fresh_b = bool(fresh(p, nodes[1], np.array([mask]))[0]) and not (
            fresh_a and nodes[0] == nodes[1]
        )
        values = []
        for k, first in enumerate((fresh_a, fresh_b)):
            extra = p.loiter[nodes[k]] if first else 0.0
            step = p.graph.distance[walks[k][-1], nodes[k]] / p.agent.speed + extra
            values.append(step if w.objective == "time" else float(moves[walks[k][-1], nodes[k]]))
            tt[k] += math.ceil(step / w.time_step - 1e-9)
            walks[k].append(nodes[k])
        stage_sum += max(values)
        mask |= p.bits(nodes)
        pos = q
    return tuple(tuple(walk) for walk in walks), float(stage_sum)


def solve_recursive(
    scenario: Scenario, params: RecursiveParams, graph: EnvironmentGraph
) -> SolveResult[StagedStats]:
    """The ``recursive`` method of :data:`feint.planning.methods.METHODS`: Algorithm 2.2
    (``band``) or 2.1 (``wave``) for the params' objective, then the spacing step within
    ``time_limit``."""
    t0 = clock.now()
    if params.variant == "wave":
        out = solve_wave(scenario, objective=params.objective, graph=graph)
    else:
        out = solve_band(scenario, band=params.band, objective=params.objective, graph=graph)
    return staged_result(
        scenario,
        graph,
        out,
        method="recursive",
        objective=params.objective,
        time_limit=params.time_limit,
        started=t0,
        stats=StagedStats(variant=params.variant, band=params.band),
    )


__all__ = ["RecursionResult", "solve_band", "solve_recursive", "solve_wave"]
