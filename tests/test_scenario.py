"""Scenario loading, validation, round trips and the bundled scenarios (CONTRACT §1)."""

from __future__ import annotations

import importlib.util
import math
from pathlib import Path

import pytest

from feint.errors import FeintError
from feint.graph import build_graph
from feint.scenario import (
    bundled_dir,
    bundled_scenarios,
    dump_scenario,
    load_scenario,
    parse_scenario,
    write_scenario,
)

BUNDLED = ["charles-river", "fig-2-13", "flight-field", "toy-game", "urban-sample"]
MALFORMED = sorted((Path(__file__).parent / "malformed").glob("*.yaml"))


def test_bundled_names_are_listed() -> None:
    """The five thesis scenarios are bundled, each with a description."""
    listed = bundled_scenarios()
    assert sorted(listed) == BUNDLED
    assert all(listed[n] for n in BUNDLED)


@pytest.mark.parametrize("name", BUNDLED)
def test_bundled_round_trip(name: str, tmp_path: Path) -> None:
    """write_scenario then load_scenario gives back an equal scenario."""
    sc = load_scenario(name)
    out = tmp_path / f"{name}.yaml"
    write_scenario(sc, out)
    assert load_scenario(out) == sc
    assert [p.name for p in tmp_path.iterdir()] == [f"{name}.yaml"]  # no temporary left


def test_authoring_script_reproduces_committed_files() -> None:
    """scenarios/author.py regenerates every bundled YAML byte for byte."""
    path = Path(__file__).resolve().parents[1] / "scenarios" / "author.py"
    spec = importlib.util.spec_from_file_location("author", path)
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    for fname, text in mod.render_all().items():
        assert (bundled_dir() / fname).read_text(encoding="utf-8") == text, fname


def test_charles_river_matches_fig_2_11() -> None:
    """58 nodes in 19 derived stages, 5 areas of interest, 6 deception routes, east to west."""
    sc = load_scenario("charles-river")
    g = build_graph(sc)
    assert len(sc.nodes) == 58
    assert len(g.stages()) == 19
    assert sum(len(s) for s in g.stages()) == 58
    assert len(sc.areas_of_interest) == 5 and len(sc.deception_routes) == 6
    xs = [sc.nodes[n][0] for n in sc.reference_route]
    assert xs == sorted(xs, reverse=True)  # east to west
    assert sc.origin == (42.357, -71.09)
    north = [r for r in sc.deception_routes if sc.nodes[r[0]][1] > 0]
    assert len(north) == 3


def test_urban_sample_scale() -> None:
    """Reference 21.3 km in edges of about 500 m; the §3.4 agent parameters."""
    sc = load_scenario("urban-sample")
    g = build_graph(sc)
    lengths = [g.dist(a, b) for a, b in sc.reference_edges]
    assert sum(lengths) == pytest.approx(21280, abs=1)
    assert max(lengths) - min(lengths) < 0.01 and lengths[0] == pytest.approx(506.7, abs=0.1)
    a = sc.agents[0]
    assert (len(sc.agents), a.speed, a.endurance, sc.spacing) == (2, 13.5, 4800, 60)
    assert {x.loiter for x in sc.areas_of_interest} == {120}


def test_toy_game_unit_edges() -> None:
    """Figs 2-5/3-1: every street edge has length 1."""
    sc = load_scenario("toy-game")
    g = build_graph(sc)
    for e in sc.street_edges:
        u, v = tuple(e)
        assert g.dist(u, v) == pytest.approx(1.0, abs=1e-12)


def test_fig_2_13_costs() -> None:
    """The explicit stage-to-stage costs of Fig 2-13."""
    sc = load_scenario("fig-2-13")
    g = build_graph(sc)
    c = g.cost_among(sc.agents[0], range(g.n))
    i = g.index
    assert c[i["1"], i["3"]] == c[i["3"], i["5"]] == 50
    assert c[i["2"], i["3"]] == c[i["4"], i["5"]] == 60
    for a, b in [("1", "4"), ("2", "4"), ("3", "6"), ("4", "6")]:
        assert c[i[a], i[b]] == c[i[b], i[a]] == 1
    assert [list(s) for s in g.stages()] == [["s"], ["1", "2"], ["3", "4"], ["5", "6"], ["t"]]


def test_flight_field_spacing() -> None:
    """§4.2: street edges of 9 m, cruise 3.5 m/s, two vehicles."""
    sc = load_scenario("flight-field")
    g = build_graph(sc)
    assert {round(g.dist(*tuple(e)), 6) for e in sc.street_edges} == {9.0}
    assert sc.agents[0].speed == 3.5 and len(sc.agents) == 2


@pytest.mark.parametrize("path", MALFORMED, ids=[p.stem for p in MALFORMED])
def test_malformed_corpus(path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Each malformed file is refused by ``feint plan`` with exit 2 and the one-line,
    field-named message it expects (first line of the file), and by the library with the
    same message."""
    from feint.cli import main

    expect = path.read_text(encoding="utf-8").splitlines()[0].removeprefix("# expect: ")
    with pytest.raises(FeintError) as info:
        load_scenario(path)
    assert expect in str(info.value) and "\n" not in str(info.value)
    with pytest.raises(SystemExit) as code:
        main(["plan", str(path), "--iterations", "10"])
    out, err = capsys.readouterr()
    assert code.value.code == 2
    assert out == ""
    assert err.count("\n") == 1 and err.startswith("feint: error: ") and expect in err


def test_malformed_corpus_size() -> None:
    assert len(MALFORMED) >= 25


def test_agent_count_override() -> None:
    """--agents N makes N agents like the first one; N < 1 is refused."""
    sc = load_scenario("urban-sample").with_agent_count(10)
    assert [a.name for a in sc.agents] == [f"uav{k}" for k in range(1, 11)]
    with pytest.raises(FeintError, match="agents.count"):
        sc.with_agent_count(0)


def test_scenario_is_immutable() -> None:
    sc = load_scenario("toy-game")
    with pytest.raises(AttributeError):
        sc.spacing = 3.0  # type: ignore[misc]
    with pytest.raises(TypeError):
        sc.nodes["s"] = (1.0, 1.0)  # type: ignore[index]


def test_dump_is_yaml_that_parses() -> None:
    sc = load_scenario("fig-2-13")
    again = parse_scenario(dump_scenario(sc, header="a header"))
    assert again == sc and math.isclose(again.edge_costs[frozenset(("1", "3"))], 50)


def test_unreadable_path() -> None:
    with pytest.raises(FeintError, match="file not found"):
        load_scenario("/no/such/file.yaml")
