"""Recursive value-function methods of thesis §2.3 — Algorithm 2.2 (band propagation) and
Algorithm 2.1 (wave propagation) — and exhaustive search over staged walks.

Stages d = 0 … n_d − 1 come from the scenario or are derived (:meth:`EnvironmentGraph.stages`).
Every agent is at one node per step; from step d to d + 1 each agent flies straight to a node of
the next step's band (or stays), at cost c = a_r·t on p_r, a_d·t on E_d, t elsewhere, or the
scenario's explicit ``edge_costs`` (staying costs 0). Walks start at the source and end at the
target, which must lie in the first and last stage.

Algorithm 2.2 (``band``): positions at step d range over the stages d − w … d + w (``--band``
w), so with w ≥ 1 agents may move laterally and backwards (Fig 2-10). The default w = 0 keeps
each agent in the step's own stage, the setting of the thesis's Fig 2-13 example ("for each
stage … there are only two states"). The recursion keeps
one cost-to-go per agent, J^k, and picks at every state the joint control minimising
τ = max_k (c_k + J^k(s′)), then J^k(s) = c_k + J^k(s*) — the listing of Algorithm 2.2 for N
agents. Its value max_k J^k(start) is not the min–max of the agents' totals (Fig 2-13), which
:func:`solve_exhaustive` computes.

Constraints. Each reference edge between consecutive stages d, d + 1 must be flown, in either
direction, by some agent in the transition d → d + 1 (as in the thesis). Every area of
interest must be visited: the thesis constrains states and controls only locally; feint makes
this exact with a bit mask of the areas visited so far as part of the state, which multiplies
the state count by 2^|V_A|.

Algorithm 2.1 (``wave``): positions within stage d only (a wave that cannot move backward or
laterally), and the agents' arrival times t_k, discretised in steps of ``time_step`` seconds
(rounded up, loiter included), in the state; endurance bounds them, and two agents at the same
node at a step must be at least ΔT apart (|t_A − t_B| ≥ ΔT, thesis §2.3). Both variants then go
through the temporal-spacing step (Model 2.3) for the full docs/formats.md §2 spacing.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, replace
from functools import cached_property
from typing import Any, Literal

import numpy as np

from feint.core import clock
from feint.core.errors import FeintError
from feint.core.graph import EnvironmentGraph, build_graph
from feint.core.params import ExhaustiveParams, Objective, RecursiveParams
from feint.core.result import SolveResult, Status, Termination
from feint.core.scenario import Agent, Scenario
from feint.planning.exact.walks import Routes, routes_to_plan
from feint.planning.finish import SpacedStats, finish

#: States (positions × masks × times, summed over steps) beyond which the recursion refuses.
MAX_STATES = 40_000_000
#: Joint walk sets beyond which exhaustive search refuses.
MAX_WALK_SETS = 2_000_000


@dataclass(frozen=True)
class StagedProblem:
    """Stages, bands and per-transition requirements on node indices."""

    g: EnvironmentGraph
    stages: tuple[tuple[int, ...], ...]
    bands: tuple[tuple[int, ...], ...]
    required: tuple[tuple[tuple[int, int], ...], ...]  # per transition d -> d + 1
    area_bit: dict[int, int]
    loiter: dict[int, float]  # airborne loiter: 0 at the source and the target
    agent: Agent

    @cached_property
    def cost(self) -> np.ndarray:
        """Problem 2 costs among the graph's nodes, built on first use: after the state count
        has been checked, so a scenario too large for the recursion is refused first."""
        return self.g.cost_among(self.agent, range(self.g.n))

    @property
    def full_mask(self) -> int:
        return (1 << len(self.area_bit)) - 1

    def bits(self, nodes: Any) -> int:
        m = 0
        for n in nodes:
            m |= 1 << self.area_bit[n] if n in self.area_bit else 0
        return m


def staged_problem(scenario: Scenario, g: EnvironmentGraph, band: int) -> StagedProblem:
    """Stages and requirements; refuses (exit 2) what a staged walk cannot satisfy."""
    stages = tuple(tuple(g.index[n] for n in st) for st in g.stages())
    where = {n: d for d, st in enumerate(stages) for n in st}
    if g.source not in stages[0]:
        raise FeintError("stages", f"the source {scenario.source!r} must be in the first stage")
    if g.target not in stages[-1]:
        raise FeintError("stages", f"the target {scenario.target!r} must be in the last stage")
    for n in range(g.n):
        if n not in where and (n in (g.source, g.target) or n in dict(g.areas)):
            raise FeintError("stages", f"node {g.ids[n]!r} is in no stage")
    required: list[list[tuple[int, int]]] = [[] for _ in range(len(stages) - 1)]
    for u, v in scenario.reference_edges:
        a, b = g.index[u], g.index[v]
        da, db = where.get(a), where.get(b)
        if da is None or db is None or abs(da - db) != 1:
            raise FeintError("stages", f"reference edge {u}-{v} is not between consecutive stages")
        required[min(da, db)].append((a, b))
    last = len(stages) - 1
    bands: list[tuple[int, ...]] = []
    for d in range(len(stages)):
        if d == 0:
            bands.append((g.source,))
        elif d == last:
            bands.append((g.target,))
        else:
            lo, hi = max(0, d - band), min(last, d + band)
            bands.append(tuple(n for st in stages[lo : hi + 1] for n in st))
    return StagedProblem(
        g=g,
        stages=stages,
        bands=tuple(bands),
        required=tuple(tuple(r) for r in required),
        area_bit={v: q for q, (v, _) in enumerate(g.areas)},
        loiter=g.airborne_loiter,
        agent=scenario.agents[0],
    )


def _check_agents(n_agents: int, states: int, what: str) -> None:
    if n_agents not in (2, 3):
        raise FeintError(
            "--agents",
            f"the recursive method handles 2 or 3 agents, got {n_agents} "
            f"({states:,} states); use --method milp or randomized",
        )
    if states > MAX_STATES:
        raise FeintError(
            "--method",
            f"{what} needs {states:,} states (limit {MAX_STATES:,}); use --method milp or "
            "randomized",
        )


def _covered(p: StagedProblem, d: int, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Whether a move a → b (node index arrays) flies a required edge of transition d."""
    out = np.zeros(np.broadcast(a, b).shape, dtype=bool)
    for u, v in p.required[d]:
        out |= ((a == u) & (b == v)) | ((a == v) & (b == u))
    return out


def solve_band(
    scenario: Scenario, *, band: int = 0, graph: EnvironmentGraph | None = None
) -> dict[str, Any]:
    """Algorithm 2.2 for N = 2 or 3: walks (node indices), loiters and the value."""
    g = graph if graph is not None else build_graph(scenario)
    p = staged_problem(scenario, g, band)
    n_ag = len(scenario.agents)
    n_mask = 1 << len(p.area_bit)
    states = sum(len(b) ** n_ag for b in p.bands) * n_mask
    _check_agents(n_ag, states, "Algorithm 2.2")
    steps = len(p.bands)
    # J[d][k]: array of shape (P_d,)*N + (n_mask,); policy[d]: flat index of the next joint
    # position, per state
    last = steps - 1
    shape_last = (1,) * n_ag + (n_mask,)
    J = [np.full(shape_last, np.inf) for _ in range(n_ag)]
    for k in range(n_ag):
        J[k][(0,) * n_ag + (p.full_mask,)] = 0.0
    policy: list[np.ndarray] = [np.empty(0, dtype=np.int64)] * steps
    masks = np.arange(n_mask)
    for d in range(last - 1, -1, -1):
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
        new_J = [np.full((pc,) * n_ag + (n_mask,), np.inf) for _ in range(n_ag)]
        pol = np.full((pc,) * n_ag + (n_mask,), -1, dtype=np.int64)
        for cur_pos in itertools.product(range(pc), repeat=n_ag):
            cur_nodes = [cur[c] for c in cur_pos]
            move_cost = [p.cost[cur_nodes[k], nxt[qs[k]]] for k in range(n_ag)]
            for k in range(n_ag):
                move_cost[k] = np.where(cur_nodes[k] == nxt[qs[k]], 0.0, move_cost[k])
            ok = np.ones(qs[0].shape, dtype=bool)
            if p.required[d]:
                ok = np.zeros(qs[0].shape, dtype=bool)
                for k in range(n_ag):
                    ok |= _covered(p, d, np.full(qs[k].shape, cur_nodes[k]), nxt[qs[k]])
            # all masks at once: m' = m | bits of the next positions
            m_next = masks[:, None] | next_bits[None, :]  # (n_mask, joint)
            idx = (*tuple(q[None, :] for q in qs), m_next)
            to_go = [J[k][idx] + move_cost[k][None, :] for k in range(n_ag)]
            tau = np.maximum.reduce(to_go) if n_ag > 1 else to_go[0]
            tau = np.where(ok[None, :], tau, np.inf)
            best = np.argmin(tau, axis=1)
            best_tau = tau[masks, best]
            for k in range(n_ag):
                new_J[k][cur_pos] = np.where(np.isfinite(best_tau), to_go[k][masks, best], np.inf)
            pol[cur_pos] = np.where(np.isfinite(best_tau), best, -1)
        J = new_J
        policy[d] = pol
    start_mask = p.bits([g.source])
    start = (0,) * n_ag + (start_mask,)
    value = max(float(J[k][start]) for k in range(n_ag))
    if not math.isfinite(value):
        return {"status": "infeasible", "states": states}
    # forward read-out
    pos = (0,) * n_ag
    mask = start_mask
    walks = [[g.source] for _ in range(n_ag)]
    stage_max = 0.0
    for d in range(last):
        choice = int(policy[d][(*pos, mask)])
        pn = len(p.bands[d + 1])
        nxt_pos = tuple(int(x) for x in np.unravel_index(choice, (pn,) * n_ag))
        moves = []
        for k in range(n_ag):
            a, b = walks[k][-1], p.bands[d + 1][nxt_pos[k]]
            moves.append(0.0 if a == b else float(p.cost[a, b]))
            walks[k].append(b)
        stage_max += max(moves)
        mask |= p.bits([walks[k][-1] for k in range(n_ag)])
        pos = nxt_pos
    return {
        "status": "ok",
        "walks": walks,
        "value": value,
        "stage_sum": stage_max,
        "states": states,
        "per_agent": [float(J[k][start]) for k in range(n_ag)],
    }


def solve_wave(
    scenario: Scenario, *, time_step: float = 60.0, graph: EnvironmentGraph | None = None
) -> dict[str, Any]:
    """Algorithm 2.1 for N = 2: states (d, x_A, x_B, t_A, t_B, mask)."""
    g = graph if graph is not None else build_graph(scenario)
    p = staged_problem(scenario, g, band=0)
    n_ag = len(scenario.agents)
    ag = scenario.agents[0]
    n_bins = math.floor(ag.endurance / time_step + 1e-9) + 1
    n_mask = 1 << len(p.area_bit)
    states = sum(len(b) ** n_ag for b in p.bands) * n_mask * n_bins**n_ag
    _check_agents(n_ag, states, "Algorithm 2.1")
    if n_ag != 2:
        raise FeintError(
            "--variant",
            f"the wave variant (Algorithm 2.1) is for 2 agents, got {n_ag} ({states:,} states); "
            "use --variant band",
        )
    spacing_bins = math.ceil(scenario.spacing / time_step - 1e-9)
    last = len(p.bands) - 1
    tb = np.arange(n_bins)
    # terminal: both at the target with every area visited
    J = [np.full((1, 1, n_bins, n_bins, n_mask), np.inf) for _ in range(2)]
    for k in range(2):
        J[k][0, 0, :, :, p.full_mask] = 0.0
    policies: list[np.ndarray] = [np.empty(0, dtype=np.int64)] * len(p.bands)
    masks = np.arange(n_mask)
    for d in range(last - 1, -1, -1):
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
                na, nb_ = int(nxt[qa]), int(nxt[qb])
                xa, xb = int(cur[a]), int(cur[b])
                if p.required[d] and not (
                    _covered(p, d, np.array(xa), np.array(na))
                    or _covered(p, d, np.array(xb), np.array(nb_))
                ):
                    continue
                m_next = masks | p.bits([na, nb_])
                # loiter where an area is first reached (by agent A when both reach it)
                new_a = _fresh(p, na, masks)
                new_b = _fresh(p, nb_, masks) & ~(new_a & (na == nb_))
                da = g.distance[xa, na] / ag.speed + p.loiter.get(na, 0.0) * new_a
                db = g.distance[xb, nb_] / ag.speed + p.loiter.get(nb_, 0.0) * new_b
                inc_a = np.ceil(da / time_step - 1e-9).astype(np.int64)
                inc_b = np.ceil(db / time_step - 1e-9).astype(np.int64)
                ta = tb[:, None] + inc_a[None, :]  # (bins, mask)
                tbb = tb[:, None] + inc_b[None, :]
                ok_a = ta < n_bins
                ok_b = tbb < n_bins
                ta_c = np.minimum(ta, n_bins - 1)
                tb_c = np.minimum(tbb, n_bins - 1)
                ca = 0.0 if xa == na else float(p.cost[xa, na])
                cb = 0.0 if xb == nb_ else float(p.cost[xb, nb_])
                # gather J at (qa, qb, ta, tb, m_next): shape (bins_a, bins_b, mask)
                ja = J[0][qa, qb][ta_c[:, None, :], tb_c[None, :, :], m_next[None, None, :]] + ca
                jb = J[1][qa, qb][ta_c[:, None, :], tb_c[None, :, :], m_next[None, None, :]] + cb
                valid = ok_a[:, None, :] & ok_b[None, :, :]
                if na == nb_ and spacing_bins > 0 and (na not in (g.source, g.target)):
                    gap = np.abs(ta[:, None, :] - tbb[None, :, :])
                    valid &= gap >= spacing_bins
                tau = np.where(valid, np.maximum(ja, jb), np.inf)
                better = tau < best_tau
                best_tau = np.where(better, tau, best_tau)
                best_ja = np.where(better, ja, best_ja)
                best_jb = np.where(better, jb, best_jb)
                best_idx = np.where(better, qa * pn + qb, best_idx)
            new_J[0][a, b] = best_ja
            new_J[1][a, b] = best_jb
            pol[a, b] = best_idx
        J = new_J
        policies[d] = pol
    m0 = p.bits([g.source])
    value = max(float(J[0][0, 0, 0, 0, m0]), float(J[1][0, 0, 0, 0, m0]))
    if not math.isfinite(value):
        return {"status": "infeasible", "states": states}
    walks = [[g.source], [g.source]]
    pos, tt, mask = (0, 0), [0, 0], m0
    stage_sum = 0.0
    for d in range(last):
        choice = int(policies[d][pos[0], pos[1], tt[0], tt[1], mask])
        pn = len(p.bands[d + 1])
        q = (choice // pn, choice % pn)
        moves = []
        for k in range(2):
            a, b = walks[k][-1], p.bands[d + 1][q[k]]
            moves.append(0.0 if a == b else float(p.cost[a, b]))
        stage_sum += max(moves)
        nodes = [p.bands[d + 1][q[0]], p.bands[d + 1][q[1]]]
        fresh_a = bool(_fresh(p, nodes[0], np.array([mask]))[0])
        fresh_b = bool(_fresh(p, nodes[1], np.array([mask]))[0]) and not (
            fresh_a and nodes[0] == nodes[1]
        )
        for k, fresh in enumerate((fresh_a, fresh_b)):
            extra = p.loiter[nodes[k]] if fresh else 0.0
            step = g.distance[walks[k][-1], nodes[k]] / ag.speed + extra
            tt[k] += math.ceil(step / time_step - 1e-9)
            walks[k].append(nodes[k])
        mask |= p.bits(nodes)
        pos = q
    return {
        "status": "ok",
        "walks": walks,
        "value": value,
        "stage_sum": stage_sum,
        "states": states,
        "per_agent": [float(J[k][0, 0, 0, 0, m0]) for k in range(2)],
    }


def _fresh(p: StagedProblem, node: int, masks: np.ndarray) -> np.ndarray:
    """Per mask: whether ``node`` is an area of interest not visited yet."""
    if node not in p.area_bit:
        return np.zeros(masks.shape, dtype=bool)
    out: np.ndarray = ((masks >> p.area_bit[node]) & 1) == 0
    return out


def solve_exhaustive(
    scenario: Scenario,
    *,
    objective: Literal["time", "cost"] = "cost",
    graph: EnvironmentGraph | None = None,
) -> dict[str, Any]:
    """All staged walk sets (one node per stage and agent) that fly each reference edge between
    consecutive stages in its transition and visit every area of interest; the true min–max of
    the agents' totals. Ties go to the most balanced set (smallest max − min), then to the first
    in enumeration order."""
    g = graph if graph is not None else build_graph(scenario)
    p = staged_problem(scenario, g, band=0)
    n_ag = len(scenario.agents)
    per_agent = math.prod(len(b) for b in p.bands)
    total = per_agent**n_ag
    if total > MAX_WALK_SETS:
        raise FeintError(
            "--method",
            f"exhaustive search over {total:,} walk sets exceeds its limit of "
            f"{MAX_WALK_SETS:,}; use --method milp, recursive or randomized",
        )
    ag = scenario.agents[0]
    walks = [list(w) for w in itertools.product(*p.bands)]

    def value(w: list[int], loiter_at: set[int]) -> float:
        if objective == "cost":
            return float(sum(0.0 if a == b else p.cost[a, b] for a, b in itertools.pairwise(w)))
        fly = sum(g.distance[a, b] for a, b in itertools.pairwise(w)) / ag.speed
        return float(fly + sum(p.loiter[v] for v in loiter_at))

    best: tuple[float, float] = (math.inf, math.inf)
    best_set: tuple[list[int], ...] | None = None
    for combo in itertools.product(range(len(walks)), repeat=n_ag):
        ws = [walks[c] for c in combo]
        if p.bits(n for w in ws for n in w) != p.full_mask:
            continue
        if any(
            p.required[d]
            and not any(bool(_covered(p, d, np.array(w[d]), np.array(w[d + 1]))) for w in ws)
            for d in range(len(p.bands) - 1)
        ):
            continue
        # each area's loiter goes to the first agent (in order) that visits it
        owners: list[set[int]] = [set() for _ in ws]
        for v in p.area_bit:
            k = next(i for i, w in enumerate(ws) if v in w)
            owners[k].add(v)
        totals = [value(w, owners[k]) for k, w in enumerate(ws)]
        key = (max(totals), max(totals) - min(totals))
        if key < best:
            best, best_set = key, tuple(ws)
    if best_set is None:
        return {"status": "infeasible", "walk_sets": total}
    return {
        "status": "ok",
        "walks": [list(w) for w in best_set],
        "value": best[0],
        "spread": best[1],
        "walk_sets": total,
    }


@dataclass
class StagedStats(SpacedStats):
    """The staged methods' record: the variant and band, the method's own value beside the
    checked plan's (``plan_objective``), and the size of what was searched."""

    variant: str | None = None
    band: int | None = None
    value: float | None = None
    plan_objective: float | None = None
    stage_sum: float | None = None
    per_agent: list[float] | None = None
    spread: float | None = None
    states: int | None = None
    walk_sets: int | None = None


def _result(
    scenario: Scenario,
    g: EnvironmentGraph,
    out: dict[str, Any],
    method: str,
    objective: Objective,
    time_limit: float | None,
    t0: float,
    stats: StagedStats,
) -> SolveResult:
    for key in ("value", "stage_sum", "per_agent", "spread", "states", "walk_sets"):
        if key in out:
            setattr(stats, key, out[key])
    if out["status"] != "ok":
        return SolveResult(
            method,
            Status.INFEASIBLE,
            Termination.COMPLETED,
            wall_s=clock.now() - t0,
            stats=stats,
            message="no staged walk set meets the constraints",
        )
    walks = out["walks"]
    loiters: list[set[int]] = [set() for _ in walks]
    areas = dict(g.areas)
    for v in areas:
        for k, w in enumerate(walks):
            if v in w:
                loiters[k].add(v)
                break
    plan = routes_to_plan(scenario, g, Routes.connected(walks, loiters), method)
    res = finish(
        scenario,
        g,
        plan,
        method=method,
        termination=Termination.COMPLETED,
        stats=stats,
        objective=objective,
        model_objective=out["value"],
        bound=None,
        gap_limit=0.0,
        proven=False,
        time_limit=time_limit,
        started=t0,
    )
    # the method's own objective value; beside it the min–max of the flown plan's totals
    stats.plan_objective = res.objective
    res = replace(res, objective=out["value"])
    if not res.status.has_plan:
        res = replace(
            res, message="the recursive walks break a rule of docs/formats.md §2 (see feint check)"
        )
    planned = res.plan if res.plan is not None else res.draft
    assert planned is not None
    return res.with_plan(planned)


def solve_recursive(
    scenario: Scenario, params: RecursiveParams, graph: EnvironmentGraph
) -> SolveResult:
    """The ``recursive`` method of :data:`feint.planning.methods.METHODS`: Algorithm 2.2 (``band``)
    or 2.1 (``wave``), then the spacing step."""
    t0 = clock.now()
    if params.variant == "wave":
        out = solve_wave(scenario, graph=graph)
    else:
        out = solve_band(scenario, band=params.band, graph=graph)
    stats = StagedStats(variant=params.variant, band=params.band)
    return _result(
        scenario, graph, out, "recursive", params.objective, params.time_limit, t0, stats
    )


def solve_enumeration(
    scenario: Scenario, params: ExhaustiveParams, graph: EnvironmentGraph
) -> SolveResult:
    """The ``exhaustive`` method of :data:`feint.planning.methods.METHODS`."""
    t0 = clock.now()
    out = solve_exhaustive(scenario, objective=params.objective, graph=graph)
    return _result(
        scenario, graph, out, "exhaustive", params.objective, params.time_limit, t0, StagedStats()
    )
