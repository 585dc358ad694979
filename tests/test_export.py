"""feint.geo and feint.export: the geodetic frame and the GeoJSON, KML and CSV exports, each
read back to the plan's timed waypoints (0.1 m, 1 ms)."""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path

import pytest

from feint.cli import main
from feint.errors import FeintError
from feint.export import export_plan, read_geojson, read_kml_points, to_csv, to_geojson, to_kml
from feint.geo import LocalFrame
from feint.methods import plan as run_plan
from feint.plan import Plan, write_plan
from feint.scenario import Scenario, load_scenario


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
    _, _, dist = Geod(ellps="WGS84").inv(-71.0942, 42.3601, float(lon), float(lat))
    assert dist == pytest.approx(1000.0, abs=1e-6)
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


def run(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    with pytest.raises(SystemExit) as info:
        main(argv)
    out, err = capsys.readouterr()
    return int(info.value.code or 0), out, err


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
    with pytest.raises(FeintError, match="^--format"):
        export_plan(sc, p, "shp", tmp_path)
