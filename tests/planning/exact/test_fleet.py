"""The exact methods on a mixed fleet (thesis §5.2): agents of their own speed, endurance,
sensors and launch and recovery nodes. On a seven-node instance small enough to enumerate, the
MILP (directed and undirected, lazy cuts and the compact flow) and CP-SAT prove the optimum a
brute-force enumeration finds; every plan flies from each agent's own site to its own, and an
area requiring a sensor is loitered at by an agent carrying it."""

from __future__ import annotations

import itertools
import math
from dataclasses import replace

import pytest

from feint.core.errors import FeintError
from feint.core.graph import build_graph
from feint.core.plan import Plan
from feint.core.scenario import Scenario, parse_scenario
from feint.evaluation.check import check_plan
from feint.planning.exact.cpsat import solve_cpsat
from feint.planning.exact.incumbent import ShortestPaths, farthest_element_bound, routing_start
from feint.planning.exact.milp import solve_milp
from feint.planning.exact.models.routing import routing_data
from feint.planning.exact.warm_start import start_fits, start_holds, start_plan

# Every pair of nodes is an arc (adjacency_radius null), so a shortest path is the straight
# hop and a plan's best order of its elements is found by enumeration.
SMALL_YAML = """
format: feint-scenario/1
name: fleet-small
nodes:
  H1: [0, 0]
  H2: [400, 0]
  R1: [100, 150]
  R2: [300, 150]
  A1: [300, 300]
  A2: [400, 300]
  A3: [200, -200]
streets:
  - {nodes: [R1, R2], military: true}
  - {nodes: [H1, R1]}
  - {nodes: [H2, R2]}
reference: [R1, R2]
areas_of_interest:
  - {node: A1, loiter: 10}
  - {node: A2, loiter: 5}
  - {node: A3, loiter: 8}
source: H1
target: H1
agents: {count: 3, speed: 10, endurance: 1000}
spacing: 2
costs: {reference: 1}
adjacency_radius: null
"""


def small_fleet() -> Scenario:
    """A fast agent with a camera at H1; a slow one with the infrared sensor that A1
    requires, launching and recovering at H2; a third, of its own speed and a short endurance,
    launching at H2 and recovering at H1."""
    sc = parse_scenario(SMALL_YAML)
    a1, a2, a3 = sc.agents
    wing = replace(a1, speed=20.0, endurance=80.0, kind="wing", sensors=frozenset({"camera"}))
    ir = replace(a2, speed=10.0, endurance=130.0, kind="ir", sensors=frozenset({"ir"}))
    hop = replace(a3, speed=12.0, endurance=45.0, kind="hop", launch="H2", recovery="H1")
    agents = (wing, replace(ir, launch="H2", recovery="H2"), hop)
    areas = tuple(replace(a, sensor="ir") if a.node == "A1" else a for a in sc.areas_of_interest)
    return replace(sc, agents=agents, areas_of_interest=areas)


def brute_force(sc: Scenario, objective: str) -> float:
    """The min–max optimum by enumeration: every assignment of the required elements (the
    reference edge in either direction, each area of interest) to the agents whose service
    counts (those carrying the element's sensor), each agent's elements in every order,
    straight hops between them; ``time`` counts the airborne loiter (none at the agent's own
    sites), ``cost`` the flight alone (every cost is the time here)."""
    xy = sc.nodes

    def hop(a: str, b: str) -> float:
        return math.dist(xy[a], xy[b])

    ((u, v),) = sc.reference_edges
    elements: list[tuple[list[tuple[str, str]], float, str | None]] = [
        ([(u, v), (v, u)], 0.0, sc.reference_sensor)
    ]
    elements += [([(a.node, a.node)], a.loiter, a.sensor) for a in sc.areas_of_interest]

    def best_of(k: int, mine: list[int]) -> float:
        agent = sc.agents[k]
        s, t = sc.launch_of(k), sc.recovery_of(k)
        best = math.inf
        for order in itertools.permutations(mine):
            for ways in itertools.product(*(elements[q][0] for q in order)):
                here, metres, loiter = s, 0.0, 0.0
                for q, (entry, exit_) in zip(order, ways, strict=True):
                    metres += hop(here, entry) + hop(entry, exit_)
                    if entry not in (s, t):
                        loiter += elements[q][1]
                    here = exit_
                flight = (metres + hop(here, t)) / agent.speed
                if flight + loiter <= agent.endurance + 1e-9:
                    best = min(best, flight + loiter if objective == "time" else flight)
        return best

    allowed = [
        [k for k, a in enumerate(sc.agents) if sensor is None or sensor in a.sensors]
        for _, _, sensor in elements
    ]
    optimum = math.inf
    for who in itertools.product(*allowed):
        values = [best_of(k, [q for q, w in enumerate(who) if w == k]) for k in range(3)]
        optimum = min(optimum, max(values))
    return optimum


def assert_fleet_rules(sc: Scenario, plan: Plan) -> None:
    """Each agent flies from its own launch node to its own recovery node within its own
    endurance, every area requiring a sensor is loitered at long enough only by agents
    carrying it, and a reference requiring a sensor is flown by an agent carrying it."""
    for k, ap in enumerate(plan.agents):
        assert ap.name == sc.agents[k].name
        assert (ap.waypoints[0].node, ap.waypoints[-1].node) == (sc.launch_of(k), sc.recovery_of(k))
        assert ap.waypoints[-1].arrive - ap.waypoints[0].depart <= sc.agents[k].endurance + 1e-6
    sensor = sc.reference_sensor
    if sensor is not None:
        ((u, v),) = sc.reference_edges
        by = {
            k
            for k, ap in enumerate(plan.agents)
            for a, b in itertools.pairwise(ap.waypoints)
            if {a.node, b.node} == {u, v}
        }
        assert any(sensor in sc.agents[k].sensors for k in by), by
    for area in sc.areas_of_interest:
        if area.sensor is None:
            continue
        by = [
            k
            for k, ap in enumerate(plan.agents)
            for w in ap.waypoints
            if w.node == area.node and w.depart - w.arrive >= area.loiter - 1e-6
        ]
        assert by and all(area.sensor in sc.agents[k].sensors for k in by), (area, by)


#: (method, options): both formulations of the MILP with lazy cuts (and with the aggregate
#: problem's bound, whose cuts go to the min–max model), its compact flow, and CP-SAT
EXACT = [
    ("milp", {"formulation": "directed", "subtours": "cuts"}),
    ("milp", {"formulation": "directed", "subtours": "cuts", "sum_bound": True}),
    ("milp", {"formulation": "directed", "subtours": "flow"}),
    ("milp", {"formulation": "undirected", "subtours": "cuts"}),
    ("milp", {"formulation": "undirected", "subtours": "cuts", "sum_bound": True}),
    ("cpsat", {"workers": 1}),
]


def run(method: str, sc: Scenario, objective: str, **kw: object):  # type: ignore[no-untyped-def]
    if method == "cpsat":
        return solve_cpsat(sc, objective=objective, **kw)  # type: ignore[arg-type]
    return solve_milp(sc, objective=objective, **kw)  # type: ignore[arg-type]


@pytest.mark.parametrize("objective", ["time", "cost"])
@pytest.mark.parametrize(("method", "options"), EXACT)
def test_exact_methods_prove_the_brute_force_optimum(
    method: str, options: dict[str, object], objective: str
) -> None:
    """Without a warm start the solver's own model proves the optimum of the enumeration, over
    the agents' own times (or costs), sites, endurances and sensors; the plan passes the
    checker and the fleet's rules."""
    sc = small_fleet()
    expected = brute_force(sc, objective)
    res = run(method, sc, objective, warm_start="none", **options)
    assert res.status == "optimal", res.solver
    assert res.objective == pytest.approx(expected, abs=1e-2)
    assert res.plan is not None and check_plan(sc, res.plan).valid
    assert_fleet_rules(sc, res.plan)


def test_the_instance_needs_every_fleet_rule() -> None:
    """The enumeration's optimum moves when any one of the fleet's rules is dropped: the
    sensor, the sites, the speeds or the endurances (so a model ignoring one cannot pass)."""
    sc = small_fleet()
    base = brute_force(sc, "time")
    plain = tuple(replace(a, sensors=frozenset({"ir"})) for a in sc.agents)
    assert brute_force(replace(sc, agents=plain), "time") < base - 1e-6
    home = tuple(replace(a, launch=None, recovery=None) for a in sc.agents)
    assert abs(brute_force(replace(sc, agents=home), "time") - base) > 1e-6
    slow = tuple(replace(a, speed=10.0) for a in sc.agents)
    assert brute_force(replace(sc, agents=slow), "time") > base + 1e-6
    long = tuple(replace(a, endurance=1000.0) for a in sc.agents)
    assert brute_force(replace(sc, agents=long), "time") < base - 1e-6


@pytest.mark.parametrize("objective", ["time", "cost"])
def test_routing_warm_start_respects_the_fleet(objective: str) -> None:
    """OR-Tools routing's start: each vehicle from its own site to its own, at its own speed
    and endurance, and a sensor's area served only by a vehicle carrying it; its plan breaks
    no rule but spacing (and its unset ``feasible`` flag: the spacing step restores both), so
    the exact methods keep it, and the farthest-element bound lies below the optimum."""
    sc = small_fleet()
    g = build_graph(sc)
    d = routing_data(sc, g)
    floor = farthest_element_bound(sc, d, ShortestPaths.of(d, g), objective)  # type: ignore[arg-type]
    start = routing_start(sc, g, d, objective, None, floor)  # type: ignore[arg-type]
    assert start is not None
    plan = start_plan(sc, start, g, "start")
    assert_fleet_rules(sc, plan)
    assert all(v.kind in ("spacing", "flag") for v in check_plan(sc, plan, g).violations)
    assert start_fits(d, start) and start_holds(sc, start, g)
    assert floor is not None and floor <= brute_force(sc, objective) + 1e-9


@pytest.mark.parametrize(
    ("method", "start"), [("milp", "routing"), ("cpsat", "routing"), ("milp", "randomized")]
)
def test_with_a_warm_start_the_optimum_is_the_same(method: str, start: str) -> None:
    """With a warm start (OR-Tools routing, the default, or Algorithm 3.1's plan) each method
    ends at the same optimum."""
    sc = small_fleet()
    kw: dict[str, object] = {"workers": 1} if method == "cpsat" else {}
    res = run(method, sc, "time", warm_start=start, seed=3, **kw)
    assert res.status == "optimal", res.solver
    assert res.objective == pytest.approx(brute_force(sc, "time"), abs=1e-2)
    assert res.plan is not None and check_plan(sc, res.plan).valid
    assert_fleet_rules(sc, res.plan)


@pytest.mark.parametrize(("method", "options"), EXACT)
def test_a_reference_requiring_a_sensor_is_flown_by_a_carrier(
    method: str, options: dict[str, object]
) -> None:
    """When the reference requires the infrared sensor, only the slow agent's pass counts: the
    optimum moves, and each method proves the enumeration's."""
    sc = replace(small_fleet(), reference_sensor="ir")
    expected = brute_force(sc, "time")
    assert expected > brute_force(small_fleet(), "time") + 1e-6
    res = run(method, sc, "time", warm_start="none", **options)
    assert res.status == "optimal", res.solver
    assert res.objective == pytest.approx(expected, abs=1e-2)
    assert res.plan is not None and check_plan(sc, res.plan).valid
    assert_fleet_rules(sc, res.plan)


def with_site_area(node: str, sensor: str | None) -> Scenario:
    """:func:`small_fleet` with one more area of interest (20 s, requiring ``sensor``) at the
    site ``node``."""
    sc = small_fleet()
    extra = replace(sc.areas_of_interest[0], node=node, loiter=20.0, sensor=sensor)
    return replace(sc, areas_of_interest=(*sc.areas_of_interest, extra))


SITE_METHODS = [EXACT[0], EXACT[2], EXACT[3], EXACT[5]]


@pytest.mark.parametrize(("method", "options"), SITE_METHODS)
def test_an_area_at_a_carriers_own_site_is_loitered_on_the_ground(
    method: str, options: dict[str, object]
) -> None:
    """An infrared area at H2, the site of the infrared agent and of an agent without the
    sensor: the carrier loiters there before its take-off or after its landing, outside its
    airborne time, and the optimum is the enumeration's."""
    sc = with_site_area("H2", "ir")
    expected = brute_force(sc, "time")
    assert math.isfinite(expected)
    res = run(method, sc, "time", warm_start="none", **options)
    assert res.status == "optimal", res.solver
    assert res.objective == pytest.approx(expected, abs=1e-2)
    assert res.plan is not None and check_plan(sc, res.plan).valid
    assert_fleet_rules(sc, res.plan)


@pytest.mark.parametrize(("method", "options"), SITE_METHODS)
def test_a_sensor_area_out_of_its_carriers_reach_is_proven_infeasible(
    method: str, options: dict[str, object]
) -> None:
    """An infrared area at H1, a site of the agents without the sensor only: the infrared
    agent must fly there and loiter airborne, beyond its endurance; the enumeration finds no
    plan, and each method proves none exists."""
    sc = with_site_area("H1", "ir")
    assert brute_force(sc, "time") == math.inf
    res = run(method, sc, "time", warm_start="none", **options)
    assert res.status == "infeasible", res.solver
    assert res.plan is None


def test_routing_data_reads_each_agents_sites_and_sensors() -> None:
    """Routing data names each agent's own launch and recovery node, bars the loiter of an
    agent without an area's sensor, and counts the fleet as identical only when every type
    agrees; an area whose sensor no agent carries is refused at its field."""
    sc = small_fleet()
    g = build_graph(sc)
    d = routing_data(sc, g)
    h1, h2, a1 = g.index["H1"], g.index["H2"], g.index["A1"]
    assert [(d.start(k), d.end(k)) for k in d.agents] == [(h1, h1), (h2, h2), (h2, h1)]
    assert [d.may_loiter(a1, k) for k in d.agents] == [False, True, False]
    assert not d.identical_agents and d.sites == {h1, h2}
    same = routing_data(parse_scenario(SMALL_YAML), g)
    assert same.identical_agents and {same.start(k) for k in same.agents} == {h1}
    areas = tuple(replace(a, sensor="sonar") for a in sc.areas_of_interest)
    with pytest.raises(FeintError, match=r"areas_of_interest\[0\]\.sensor"):
        routing_data(replace(sc, areas_of_interest=areas), g)
