"""Shared fixtures: tiny hand-checkable scenarios and a helper to write plans by hand."""

from __future__ import annotations

from collections.abc import Sequence

import pytest

from feint.core.plan import AgentPath, Plan, Waypoint
from feint.core.scenario import Scenario, load_scenario, parse_scenario

# A plus-shaped street cross: W(-100,0) - C(0,0) - E(100,0) and S(0,-100) - C - N(0,100),
# launch/recovery site H at (-100, -100). Unit speed 10 m/s: every arm takes 10 s.
CROSS_YAML = """
format: feint-scenario/1
name: cross
nodes:
  H: [-100, -100]
  W: [-100, 0]
  C: [0, 0]
  E: [100, 0]
  S: [0, -100]
  N: [0, 100]
streets:
  - {nodes: [W, C, E], military: true}
  - {nodes: [S, C, N], military: true}
  - {nodes: [H, W]}
  - {nodes: [H, S]}
reference: [W, C, E]
deception_routes:
  - [S, C, N]
areas_of_interest:
  - {node: N, loiter: 20}
source: H
target: H
agents: {count: 2, speed: 10, endurance: 200}
spacing: 30
"""


def cross_scenario() -> Scenario:
    """The cross as a plain call, for tests that change it or pick scenarios by name; test
    modules import it as ``cross``, next to the ``cross`` fixture."""
    return parse_scenario(CROSS_YAML)


@pytest.fixture
def cross() -> Scenario:
    return cross_scenario()


def load(name: str) -> Scenario:
    """A shipped scenario by name, or the cross above for ``"cross"``."""
    return cross_scenario() if name == "cross" else load_scenario(name)


def make_plan(
    scenario: Scenario,
    agents: Sequence[Sequence[tuple[str, float, float]]],
    feasible: bool = True,
) -> Plan:
    """A plan from (node, arrive, depart) triples per agent, positions from the scenario."""
    paths = []
    for k, stops in enumerate(agents):
        wps = tuple(Waypoint(n, *scenario.nodes[n], arrive=a, depart=d) for n, a, d in stops)
        paths.append(AgentPath(f"uav{k + 1}", wps))
    return Plan(scenario.name, "manual", tuple(paths), feasible=feasible)


def run_cli(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    """Run the ``feint`` command line in-process: (exit code, stdout, stderr)."""
    from feint.cli import main

    with pytest.raises(SystemExit) as info:
        main(argv)
    out, err = capsys.readouterr()
    return int(info.value.code or 0), out, err


@pytest.fixture
def graph_builds(monkeypatch: pytest.MonkeyPatch) -> list[int]:
    """A list that grows by one each time an EnvironmentGraph is built (to prove a solve builds
    the scenario's graph once); ``monkeypatch.undo()`` stops counting."""
    from feint.core.graph import EnvironmentGraph

    built: list[int] = []
    init = EnvironmentGraph.__init__

    def counting(self: EnvironmentGraph, *args: object, **kw: object) -> None:
        built.append(1)
        init(self, *args, **kw)  # type: ignore[arg-type]

    monkeypatch.setattr(EnvironmentGraph, "__init__", counting)
    return built
