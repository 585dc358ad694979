"""feint map (folium) and feint plot --flown, on the imported Helsinki scenario."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from feint.core.geo import LocalFrame
from feint.core.plan import write_plan
from feint.core.scenario import load_scenario
from feint.planning.methods import plan as run_plan
from tests.conftest import run_cli


@pytest.fixture(scope="module")
def helsinki_plan(tmp_path_factory: pytest.TempPathFactory) -> Path:
    sc = load_scenario("helsinki")
    res = run_plan(sc, "randomized", iterations=20_000, seed=5, workers=1)
    assert res.plan is not None and res.plan.feasible
    path = tmp_path_factory.mktemp("maps") / "helsinki.json"
    write_plan(res.plan, path)
    return path


def test_map_lays_scenario_and_flights_on_real_coordinates(
    helsinki_plan: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The page has a layer per agent and the routes, on OpenStreetMap tiles; the reference's
    polyline runs through the source's latitude and longitude."""
    sc = load_scenario("helsinki")
    out = tmp_path / "map.html"
    code, _, err = run_cli(["map", "helsinki", str(helsinki_plan), "-o", str(out)], capsys)
    assert code == 0, err
    html = out.read_text(encoding="utf-8")
    assert "openstreetmap" in html.lower() and "leaflet" in html.lower()
    for name in ("uav1 (randomized)", "uav2 (randomized)", "routes", "deception-2", "reference"):
        assert name in html
    assert "area station: loiter 60 s" in html
    lon, lat = LocalFrame(sc.origin).to_lonlat(*sc.nodes[sc.source])  # type: ignore[arg-type]
    polylines = [json.loads(m) for m in re.findall(r"L\.polyline\(\s*(\[\[.*?\]\])", html)]
    assert len(polylines) >= len(sc.streets) + 1 + len(sc.deception_routes) + 2
    assert any(
        abs(p[0][0] - float(lat)) < 1e-9 and abs(p[0][1] - float(lon)) < 1e-9 for p in polylines
    )


def test_map_refusals_write_nothing(
    helsinki_plan: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "map.html"
    code, _, err = run_cli(["map", "toy-game", "-o", str(out)], capsys)
    assert code == 2 and err.startswith("feint: error: origin:")
    code, _, err = run_cli(["map", "flight-field", str(helsinki_plan), "-o", str(out)], capsys)
    assert code == 2 and "is not a plan of flight-field" in err
    assert not out.exists()


def test_plot_flown(
    helsinki_plan: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """`feint plot --flown` draws planned against flown with the scenario's vehicle."""
    out = tmp_path / "flown.png"
    code, _, err = run_cli(
        ["plot", "helsinki", str(helsinki_plan), "--flown", "-o", str(out)], capsys
    )
    assert code == 0, err
    assert out.stat().st_size > 20_000
