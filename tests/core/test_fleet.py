"""A scenario's fleet (docs/formats.md §1 ``agents``): one agent type or a list of them, with
their own speed, endurance, vehicle, cruise altitude, sensors and sites (thesis §5.2)."""

from __future__ import annotations

from pathlib import Path

import pytest

from feint.core.errors import FeintError
from feint.core.fleet import agent_types
from feint.core.scenario import load_scenario, scenario_to_dict, write_scenario
from feint.core.tolerances import MAX_SITES


def test_mixed_fleet_types() -> None:
    """mixed-fleet: a fixed wing with a camera at the scenario's source and target, two
    multirotors at the depot, only one carrying the thermal sensor two areas require."""
    sc = load_scenario("mixed-fleet")
    kinds = [(a.name, a.kind, a.speed, a.endurance, sorted(a.sensors)) for a in sc.agents]
    assert kinds == [
        ("uav1", "wing", 20.0, 3600.0, ["camera"]),
        ("uav2", "quad-thermal", 8.0, 1200.0, ["thermal"]),
        ("uav3", "quad", 8.0, 1200.0, ["camera"]),
    ]
    assert [sc.launch_of(k) for k in range(3)] == [sc.source, "depot", "depot"]
    assert [sc.recovery_of(k) for k in range(3)] == [sc.target, "depot", "depot"]
    assert sc.sites == (sc.source, sc.target, "depot")
    assert [sc.cruise_of(k) for k in range(3)] == [120.0, 40.0, 40.0]
    assert [v.model for v in (sc.vehicle_of(k) for k in range(3)) if v] == [
        "dubins",
        "point-mass",
        "point-mass",
    ]
    assert sc.airframe is None
    assert sc.reference_sensor == "camera"
    assert [a.sensor for a in sc.areas_of_interest] == ["thermal", "thermal", None]
    assert sc.required_sensors == ("thermal", "camera")
    assert sc.mixed
    assert [count for _, count in agent_types(sc.agents)] == [1, 1, 1]


def test_fleet_written_in_the_form_it_was_read(tmp_path: Path) -> None:
    """A list of types is written back as a list, one type as the one-type mapping (its
    vehicle the scenario's airframe); both read back equal."""
    mixed = load_scenario("mixed-fleet")
    assert isinstance(scenario_to_dict(mixed)["agents"], list)
    one = load_scenario("flight-field")
    agents = scenario_to_dict(one)["agents"]
    assert isinstance(agents, dict) and agents["count"] == len(one.agents)
    assert not one.mixed
    for sc in (mixed, one):
        write_scenario(sc, tmp_path / "s.yaml")
        assert load_scenario(tmp_path / "s.yaml") == sc


def test_a_list_of_one_type_is_one_type() -> None:
    """A one-entry list reads as the same agents as the mapping it lists."""
    data = scenario_to_dict(load_scenario("urban-sample"))
    listed = dict(data, agents=[dict(data["agents"], type="uav")])
    from feint.core.scenario import scenario_from_dict

    a = scenario_from_dict(data)
    b = scenario_from_dict(listed)
    assert [(x.name, x.speed, x.endurance) for x in b.agents] == [
        (x.name, x.speed, x.endurance) for x in a.agents
    ]
    assert [x.kind for x in b.agents] == ["uav"] * len(a.agents)


def test_agent_count_needs_one_type() -> None:
    """--agents N is refused for a fleet of several types, naming them."""
    with pytest.raises(FeintError, match=r"^agents: .*3 \(wing, quad-thermal, quad\)"):
        load_scenario("mixed-fleet").with_agent_count(4)


def test_too_many_sites() -> None:
    """More launch and recovery nodes than the spacing kernels take is refused at agents."""
    from feint.core.scenario import scenario_from_dict

    data = scenario_to_dict(load_scenario("mixed-fleet"))
    nodes = [n for n in data["nodes"] if n.startswith("n")][: MAX_SITES + 1]
    data["agents"] = [
        {"type": f"t{k}", "count": 1, "speed": 10, "endurance": 3000, "launch": n}
        for k, n in enumerate(nodes)
    ]
    data["agents"][0]["sensors"] = ["camera", "thermal"]
    with pytest.raises(FeintError, match=f"^agents: at most {MAX_SITES} launch and recovery"):
        scenario_from_dict(data)
