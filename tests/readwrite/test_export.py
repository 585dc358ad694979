"""feint.core.geo and feint.readwrite.export: the geodetic frame and the GeoJSON, KML and CSV
exports, each read back to the plan's timed waypoints (0.1 m, 1 ms)."""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path

import pytest

from feint.core.errors import FeintError
from feint.core.geo import LocalFrame
from feint.core.plan import Plan, write_plan
from feint.core.scenario import Scenario, load_scenario
from feint.planning.methods import plan as run_plan
from feint.readwrite.export import (
    export_plan,
    read_geojson,
    read_kml_points,
    to_csv,
    to_geojson,
    to_kml,
)
from tests.conftest import run_cli


@pytest.fixture(scope="module")
def field() -> tuple[Scenario, Plan]:
    sc = load_scenario("flight-field")
    res = run_plan(sc, "randomized", iterations=20_000, seed=3, workers=1)
    assert res.plan is not None and res.plan.feasible
    return sc, res.plan


def waypoints(p: Plan) -> list[tuple[str, int, str, float, float, float, float]]:
    return [
        (a.name, k, w.node, w.x, w.y, w.arrive, w.depart)
        for a in p.agents
        for k, w in enumerate(a.waypoints)
    ]


def test_the_frame_keeps_distances_from_the_origin() -> None:
    """Azimuthal equidistant: a point 1000 m east of the origin is 1000 m from it on the
    ellipsoid (pyproj's geodesic), and the round trip returns it to the micrometre."""
    from pyproj import Geod

    frame = LocalFrame((42.3601, -71.0942))
    lon, lat = frame.to_lonlat(1000.0, 0.0)
    azimuth, _, dist = Geod(ellps="WGS84").inv(-71.0942, 42.3601, float(lon), float(lat))
    assert dist == pytest.approx(1000.0, abs=1e-6)
    assert azimuth == pytest.approx(90.0, abs=1e-9)  # x is east
    x, y = frame.to_local(lon, lat)
    assert (float(x), float(y)) == pytest.approx((1000.0, 0.0), abs=1e-6)
    with pytest.raises(FeintError, match="^origin"):
        LocalFrame((95.0, 0.0))


def test_geojson_reads_back_to_the_timed_waypoints(field: tuple[Scenario, Plan]) -> None:
    sc, p = field
    data = json.loads(json.dumps(to_geojson(sc, p)))
    assert data["type"] == "FeatureCollection"
    paths = [f for f in data["features"] if f["properties"]["kind"] == "path"]
    assert len(paths) == len(p.agents)
    back = read_geojson(data, sc)
    want = waypoints(p)
    assert len(back) == len(want)
    for b, (agent, k, node, x, y, arrive, depart) in zip(back, want, strict=True):
        assert (b.agent, b.index, b.node) == (agent, k, node)
        assert abs(b.x - x) < 0.1 and abs(b.y - y) < 0.1
        assert abs(b.arrive - arrive) < 1e-3 and abs(b.depart - depart) < 1e-3


def test_kml_and_csv_read_back(field: tuple[Scenario, Plan]) -> None:
    sc, p = field
    frame = LocalFrame(sc.origin)  # type: ignore[arg-type]
    want = waypoints(p)
    points = read_kml_points(to_kml(sc, p))
    assert len(points) == len(want)
    for pt, (_, _, node, x, y, arrive, depart) in zip(points, want, strict=True):
        bx, by = frame.to_local(pt["lon"], pt["lat"])
        assert abs(float(bx) - x) < 0.1 and abs(float(by) - y) < 0.1
        assert pt["node"] == node
        assert abs(float(pt["arrive"]) - arrive) < 1e-3
        assert abs(float(pt["depart"]) - depart) < 1e-3
    rows = list(csv.DictReader(io.StringIO(to_csv(sc, p))))
    assert len(rows) == len(want)
    for row, (agent, k, node, x, y, arrive, depart) in zip(rows, want, strict=True):
        assert (row["agent"], int(row["index"]), row["node"]) == (agent, k, node)
        assert float(row["x"]) == x and float(row["arrive"]) == arrive
        assert float(row["depart"]) == depart
        lx, ly = frame.to_local(float(row["lon"]), float(row["lat"]))
        assert abs(float(lx) - x) < 0.1 and abs(float(ly) - y) < 0.1


def test_without_an_origin() -> None:
    """toy-game has no origin: GeoJSON and KML are refused naming the field, CSV carries the
    local metres with empty coordinates."""
    sc = load_scenario("toy-game")
    res = run_plan(sc, "milp", objective="time")
    assert res.plan is not None
    with pytest.raises(FeintError, match="^origin"):
        to_geojson(sc, res.plan)
    with pytest.raises(FeintError, match="^origin"):
        to_kml(sc, res.plan)
    rows = list(csv.DictReader(io.StringIO(to_csv(sc, res.plan))))
    assert rows and all(r["lon"] == "" and r["lat"] == "" for r in rows)


run = run_cli


def test_cli_export(
    field: tuple[Scenario, Plan], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """`feint export` writes one file per format in the folder; a plan that breaks the
    scenario's rules, a bad format or a scenario without origin is one line, exit 2, nothing
    written."""
    sc, p = field
    plan_file = tmp_path / "mission.json"
    write_plan(p, plan_file)
    out = tmp_path / "out"
    for fmt, suffix in (("geojson", ".geojson"), ("kml", ".kml"), ("csv", ".csv")):
        code, _, err = run(
            ["export", "flight-field", str(plan_file), "--format", fmt, "-o", str(out)], capsys
        )
        assert code == 0, err
        assert (out / f"mission{suffix}").exists()
    code, _, err = run(
        ["export", "toy-game", str(plan_file), "--format", "csv", "-o", str(tmp_path / "bad")],
        capsys,
    )
    assert code == 2 and err.count("\n") == 1 and not (tmp_path / "bad").exists()
    toy = load_scenario("toy-game")
    toy_plan = run_plan(toy, "milp", objective="time").plan
    assert toy_plan is not None
    toy_file = tmp_path / "toy.json"
    write_plan(toy_plan, toy_file)
    code, _, err = run(
        ["export", "toy-game", str(toy_file), "--format", "kml", "-o", str(tmp_path / "none")],
        capsys,
    )
    assert code == 2 and "origin" in err and not (tmp_path / "none").exists()
    for fmt, suffix in (("qgc", ".plan"), ("wpl", ".waypoints")):
        code, _, err = run(
            ["export", "flight-field", str(plan_file), "--format", fmt, "-o", str(out)], capsys
        )
        assert code == 0, err
        assert all((out / f"mission-{a.name}{suffix}").exists() for a in p.agents)
    with pytest.raises(FeintError, match="^fmt: "):
        export_plan(sc, p, "shp", tmp_path)
    with pytest.raises(FeintError, match="^altitude: "):
        export_plan(sc, p, "qgc", tmp_path / "alt", altitude=float("inf"))
    assert not (tmp_path / "alt").exists()
    # two agents of one name would write one file over the other: refused, nothing written
    import dataclasses

    twins = dataclasses.replace(
        p, agents=tuple(dataclasses.replace(a, name="uav") for a in p.agents)
    )
    with pytest.raises(FeintError, match="^agents|^plan"):
        export_plan(sc, twins, "wpl", tmp_path / "twins")
    assert not (tmp_path / "twins").exists()


def test_wpl_reads_back_with_pymavlink(field: tuple[Scenario, Plan], tmp_path: Path) -> None:
    """One WPL 110 file per agent; pymavlink reads each back: home at the source, the speed,
    take-off, a waypoint per later node with the plan's wait as hold (a loiter-time item at an
    area of interest) and a landing at the target, at the plan's positions within 0.1 m."""
    from feint.readwrite.export import (
        MAV_CMD_DO_CHANGE_SPEED,
        MAV_CMD_NAV_LAND,
        MAV_CMD_NAV_LOITER_TIME,
        MAV_CMD_NAV_TAKEOFF,
        MAV_CMD_NAV_WAYPOINT,
        read_wpl,
    )

    sc, p = field
    frame = LocalFrame(sc.origin)  # type: ignore[arg-type]
    files = export_plan(sc, p, "wpl", tmp_path, stem="m", stack=10.0)
    assert files[0].read_text().count("\n") == 1 + len(read_wpl(files[0]))
    assert [f.name for f in files] == [f"m-{a.name}.waypoints" for a in p.agents]
    assert files[0].read_text().startswith("QGC WPL 110\n")
    areas = {a.node for a in sc.areas_of_interest}
    for k, (ag, path) in enumerate(zip(p.agents, files, strict=True)):
        items = read_wpl(path)
        assert items[0].command == MAV_CMD_NAV_WAYPOINT  # home
        assert items[1].command == MAV_CMD_DO_CHANGE_SPEED and items[1].params[1] == 3.5
        nav = [i for i in items if i.command != MAV_CMD_DO_CHANGE_SPEED][1:]
        nav = [i for i in nav if i.command != 93]  # a launch delay, when spaced
        assert nav[0].command == MAV_CMD_NAV_TAKEOFF and nav[0].alt == pytest.approx(50 + 10 * k)
        assert nav[-1].command == MAV_CMD_NAV_LAND
        later = nav[1:]
        assert len(later) == len(ag.waypoints) - 1
        for item, w in zip(later, ag.waypoints[1:], strict=True):
            x, y = frame.to_local(item.lon, item.lat)
            assert abs(float(x) - w.x) < 0.1 and abs(float(y) - w.y) < 0.1
            if item.command != MAV_CMD_NAV_LAND:
                assert item.params[0] == pytest.approx(w.wait, abs=1e-3)
                loiter = w.node in areas and w.wait > 0
                assert (item.command == MAV_CMD_NAV_LOITER_TIME) == loiter


def test_qgc_plan_has_what_qgroundcontrol_requires(
    field: tuple[Scenario, Plan], tmp_path: Path
) -> None:
    """The `.plan` JSON has QGroundControl's required keys (fileType Plan, version 1, mission
    version 2 with firmware and vehicle types, speeds, planned home, items; geoFence and
    rallyPoints), SimpleItems with 7 params and consecutive doJumpIds, the same commands as the
    WPL after home."""
    from feint.readwrite.export import mission_items

    sc, p = field
    files = export_plan(sc, p, "qgc", tmp_path, stem="m")
    assert len(files) == len(p.agents)
    doc = json.loads(files[0].read_text())
    assert doc["fileType"] == "Plan" and doc["version"] == 1
    assert doc["groundStation"] == "QGroundControl"
    mission = doc["mission"]
    assert mission["version"] == 2
    assert {"firmwareType", "vehicleType", "cruiseSpeed", "hoverSpeed"} <= set(mission)
    assert len(mission["plannedHomePosition"]) == 3
    assert doc["geoFence"]["version"] == 2 and doc["rallyPoints"]["version"] == 2
    items = mission["items"]
    assert [i["doJumpId"] for i in items] == list(range(1, len(items) + 1))
    assert all(i["type"] == "SimpleItem" and len(i["params"]) == 7 for i in items)
    frame = LocalFrame(sc.origin)  # type: ignore[arg-type]
    want = mission_items(sc, p, 0, frame)[1:]
    assert [i["command"] for i in items] == [w.command for w in want]
    assert [i["params"][4:6] for i in items] == [[w.lat, w.lon] for w in want]
    # fixed values: speed first (ground speed, 3.5 m/s), take-off to 50 m at the source, the
    # landing at the target; a multirotor, which honours hold times
    assert items[0]["command"] == 178 and items[0]["params"][:2] == [1.0, 3.5]
    takeoff = next(i for i in items if i["command"] == 22)
    assert takeoff["frame"] == 3 and takeoff["params"][6] == 50.0
    lon, lat = frame.to_lonlat(p.agents[0].waypoints[0].x, p.agents[0].waypoints[0].y)
    assert takeoff["params"][4:6] == pytest.approx([float(lat), float(lon)], abs=1e-12)
    assert items[-1]["command"] == 21 and items[-1]["params"][6] == 0.0
    assert mission["vehicleType"] == 2 and mission["cruiseSpeed"] == 3.5
    second = json.loads(files[1].read_text())["mission"]["items"]
    assert next(i for i in second if i["command"] == 22)["params"][6] == 60.0  # stacked


def test_the_scenario_altitude_block_sets_each_agents_cruise(
    field: tuple[Scenario, Plan], tmp_path: Path
) -> None:
    """`altitude: {cruise: [30, 45], stack: 5}` in the scenario puts agent 1 at 30 m and agent
    2 at 45 + 5 m; --altitude and --stack override it, each on its own."""
    import dataclasses

    from feint.core.scenario import Altitude, dump_scenario, parse_scenario
    from feint.readwrite.export import cruise_altitude

    sc, p = field
    high = dataclasses.replace(sc, altitude=Altitude((30.0, 45.0), 5.0))
    assert parse_scenario(dump_scenario(high)) == high
    assert [cruise_altitude(high, k) for k in range(3)] == [30.0, 50.0, 55.0]
    assert cruise_altitude(high, 1, altitude=20.0) == 25.0
    assert cruise_altitude(high, 1, stack=0.0) == 45.0
    files = export_plan(high, p, "qgc", tmp_path, stem="m")
    took = [
        next(i for i in json.loads(f.read_text())["mission"]["items"] if i["command"] == 22)
        for f in files
    ]
    assert [t["params"][6] for t in took] == [30.0, 50.0]


@pytest.fixture(scope="module")
def mixed() -> tuple[Scenario, Plan]:
    sc = load_scenario("mixed-fleet")
    res = run_plan(sc, "randomized", iterations=20_000, seed=1, workers=1)
    assert res.plan is not None and res.plan.feasible
    return sc, res.plan


def test_each_agent_exported_with_its_own_altitude_and_vehicle(
    mixed: tuple[Scenario, Plan], tmp_path: Path
) -> None:
    """mixed-fleet: the fixed wing (dubins, cruise 120 m) is a fixed-wing mission at 120 m
    from m0 to m12, each multirotor (cruise 40 m) a multirotor mission at 40 m plus its
    stack from and to the depot; GeoJSON and KML record each agent's type, vehicle and
    altitude; --vehicle and --altitude still override every agent's. An agent that stays at
    its site (launch = recovery) has a mission of home only."""
    from feint.readwrite.export import (
        MAV_CMD_NAV_LAND,
        MAV_CMD_NAV_TAKEOFF,
        agent_profile,
        read_wpl,
        to_qgc,
    )

    sc, p = mixed
    frame = LocalFrame(sc.origin)  # type: ignore[arg-type]
    want = [("wing", "fixed-wing", 120.0), ("quad-thermal", "multirotor", 50.0)]
    want.append(("quad", "multirotor", 60.0))  # 40 m + the stack (10 m per agent index)
    profiles = [agent_profile(sc, k) for k in range(3)]
    assert [(q["type"], q["vehicle"], q["altitude"]) for q in profiles] == want
    assert agent_profile(sc, 0, altitude=30.0, stack=0.0, vehicle="multirotor") == {
        "type": "wing",
        "vehicle": "multirotor",
        "altitude": 30.0,
    }
    files = export_plan(sc, p, "wpl", tmp_path, stem="m")
    for k, (ag, path) in enumerate(zip(p.agents, files, strict=True)):
        items = read_wpl(path)
        home = frame.to_local(items[0].lon, items[0].lat)
        launch = sc.nodes[sc.launch_of(k)]
        assert abs(float(home[0]) - launch[0]) < 0.1 and abs(float(home[1]) - launch[1]) < 0.1
        mission = to_qgc(sc, p, k)["mission"]
        assert mission["vehicleType"] == (1 if want[k][1] == "fixed-wing" else 2)
        assert mission["cruiseSpeed"] == sc.agents[k].speed
        if len(ag.waypoints) == 1:
            assert len(items) == 1 and mission["items"] == []
            continue
        takeoff = next(i for i in items if i.command == MAV_CMD_NAV_TAKEOFF)
        assert takeoff.alt == pytest.approx(want[k][2])
        land = items[-1]
        assert land.command == MAV_CMD_NAV_LAND
        x, y = frame.to_local(land.lon, land.lat)
        recovery = sc.nodes[sc.recovery_of(k)]
        assert abs(float(x) - recovery[0]) < 0.1 and abs(float(y) - recovery[1]) < 0.1
    paths = [f for f in to_geojson(sc, p)["features"] if f["properties"]["kind"] == "path"]
    assert [
        (f["properties"]["type"], f["properties"]["vehicle"], f["properties"]["altitude"])
        for f in paths
    ] == want
    kml = to_kml(sc, p)
    for kind, vehicle, altitude in want:
        assert f'<Data name="type">\n          <value>{kind}</value>' in kml
        assert f"<value>{vehicle}</value>" in kml and f"<value>{altitude!r}</value>" in kml
    assert kml.count("<altitudeMode>relativeToGround</altitudeMode>") == 3
