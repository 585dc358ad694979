"""Scenario loading, validation, round trips and the bundled scenarios (docs/formats.md §1)."""

from __future__ import annotations

import importlib.util
import math
from pathlib import Path

import pytest

from feint.core.errors import FeintError
from feint.core.graph import build_graph
from feint.core.scenario import (
    bundled_dir,
    bundled_scenarios,
    dump_scenario,
    load_scenario,
    parse_scenario,
    write_scenario,
)

BUNDLED = [
    "charles-river",
    "fig-2-13",
    "flight-field",
    "helsinki",
    "mixed-fleet",
    "toy-game",
    "toy-hexagon",
    "urban-sample",
]
MALFORMED = sorted((Path(__file__).parent / "malformed").glob("*.yaml"))


def test_bundled_names_are_listed() -> None:
    """The bundled scenarios are listed, each with a description."""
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


def test_atomic_writes(tmp_path: Path) -> None:
    """A written file gets the permissions of any new file (the umask's, not a private
    temporary's), and a writer that fails leaves the old file as it was and no temporary."""
    import os

    from feint.core._io import write_atomic

    out = tmp_path / "toy.yaml"
    write_scenario(load_scenario("toy-game"), out)
    umask = os.umask(0)
    os.umask(umask)
    assert out.stat().st_mode & 0o777 == 0o666 & ~umask
    before = out.read_bytes()

    def half(tmp: Path) -> None:
        tmp.write_text("format: feint-scen")
        raise OSError("disk full")

    with pytest.raises(OSError, match="disk full"):
        write_atomic(out, half)
    assert out.read_bytes() == before and [p.name for p in tmp_path.iterdir()] == ["toy.yaml"]


def test_authoring_script_reproduces_committed_files() -> None:
    """scenarios/author.py regenerates every bundled YAML byte for byte."""
    path = Path(__file__).resolve().parents[2] / "scenarios" / "author.py"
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


def alias_bomb(levels: int = 9) -> str:
    """A scenario whose description is a "billion laughs": each level lists the one before
    nine times, so nine levels of YAML aliases stand for 9**9 = 387,420,489 strings."""
    lines = ["format: feint-scenario/1", "name: bomb", "description:"]
    lines.append("  - &l0 [" + ", ".join(["lol"] * 9) + "]")
    for k in range(1, levels):
        lines.append(f"  - &l{k} [" + ", ".join([f"*l{k - 1}"] * 9) + "]")
    return "\n".join(lines) + "\n"


def test_alias_bomb_is_refused_before_it_is_built(monkeypatch: pytest.MonkeyPatch) -> None:
    """The first anchor stops the reader at its event: no later event is read (reading one
    would fail the test), and the error names the anchor's place."""
    from feint.core import _io

    make_parser = _io._new_parser

    def parser_stopping_after_first_anchor(text: str) -> object:
        parser = make_parser(text)
        get_event = parser.get_event
        anchors = []

        class Watched:
            def get_event(self) -> object:
                if anchors:
                    raise AssertionError("the reader read past the first anchor")
                event = get_event()
                if getattr(event, "anchor", None) is not None:
                    anchors.append(event)
                return event

            def dispose(self) -> None:
                parser.dispose()

        return Watched()

    monkeypatch.setattr(_io, "_new_parser", parser_stopping_after_first_anchor)
    with pytest.raises(FeintError) as info:
        parse_scenario(alias_bomb())
    assert str(info.value) == (
        "scenario: YAML aliases and anchors are not allowed (line 4, column 5)"
    )


@pytest.mark.parametrize(
    "text, message",
    [
        ("name: *x\n", "scenario: YAML aliases and anchors are not allowed (line 1, column 7)"),
        ("name: !!str &x tiny\n", "scenario: YAML aliases and anchors are not allowed"),
        ("a: " + "[" * 150 + "]" * 150 + "\n", "scenario: YAML nested deeper than 100 levels"),
        ("[a, b]: 1\n", "scenario: YAML syntax error at line 1, column 1: found an unhashable key"),
        ("a: b\0\n", "scenario: YAML error: unacceptable character #x0000"),
        ("agents: {count: 1, count: 2}\n", "count: duplicate key at line 1, column 20"),
        ("a: 1\n<<: {b: 2}\n", "scenario: YAML merge keys (<<) are not allowed (line 2, column 1)"),
        ("a: [1]\n---\nb: 2\n", "scenario: YAML syntax error at line 2, column 1: but found"),
        ("a: !!bogus 1\n", "scenario: YAML syntax error at line 1, column 4: could not determine"),
    ],
)
def test_strict_yaml(text: str, message: str) -> None:
    """Anchors and aliases, deep nesting, unhashable and duplicate keys and bad characters
    are each refused in one line naming the place."""
    with pytest.raises(FeintError) as info:
        parse_scenario(text)
    assert str(info.value).startswith(message) and "\n" not in str(info.value)


def test_bundled_listing_reads_strictly(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """The bundled-scenario list is read with the scenarios' own loader: an alias is refused
    there too, naming the file."""
    import feint.core.scenario

    (tmp_path / "aliased.yaml").write_text("description: &d x\nname: *d\n")
    monkeypatch.setattr(feint.core.scenario, "bundled_dir", lambda: tmp_path)
    with pytest.raises(FeintError, match=r"^aliased\.yaml: YAML aliases and anchors"):
        bundled_scenarios()


SCALAR_DOCUMENTS = [
    # ints in every YAML 1.1 form, floats, .inf and .nan
    "ints: [0, 7, -12, +3, 012, 0o17, 0x1f, 0b101, 1_000, '190:20:30', 190:20:30, -0, 00]\n"
    "floats: [1.5, -0.0, 1., .5, 6.8523015e+5, 685.230_15e+03, 190:20:30.15, 1e3]\n"
    "special: [.inf, -.inf, +.Inf, .NaN, .nan]\n",
    # bools, nulls, timestamps, explicit tags
    "bools: [yes, no, on, off, true, false, True, NO, y, n]\n"
    "nulls: [~, null, Null, '', \"null\"]\n"
    "empty:\n"
    "also: {a: , b}\n"
    "dates: [2001-12-14, 2001-12-14t21:59:43.10-05:00, 2001-12-14 21:59:43.10 +5, 2002-12-14]\n"
    "tagged: [!!str 5, !!int '7', !!float '1', !!bool yes, ! 5, !!null '', !!binary aGk=]\n"
    "sets: !!set {x, y}\n"
    "pairs: !!omap [a: 1, b: 2]\n",
    # strings: quoted, escaped, multi-line, folded, literal
    "single: 'it''s'\ndouble: \"tab\\there \\u00e9\"\n"
    "plain: a plain\n  string over lines\n"
    "literal: |\n  line one\n  line two\n"
    "folded: >-\n  folded\n  text\n"
    "keep: |+\n  kept\n\n"
    "colon: 'a: b'\nhash: a#b\n1: int key\n2.5: float key\n? yes\n: bool key\n=: eq\n",
    # nested flow and block collections
    "a:\n  - [1, [2, {b: [3, {c: d}]}]]\n  - {e: [f, g], h: {i: j}}\n  -\n    - k\n"
    "    - l: m\n      n: [o]\n  - []\n  - {}\n",
    "- top\n- level\n- [list]\n",
    "just a scalar\n",
    "",
]


def same_data(a: object, b: object) -> bool:
    """Equal as YAML data, nan equal to nan and a float never equal to an int or a bool."""
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a):
        return math.isnan(b)
    if type(a) is not type(b):
        return False
    if isinstance(a, dict):
        assert isinstance(b, dict)
        return list(a) == list(b) and all(same_data(a[k], b[k]) for k in a)
    if isinstance(a, list):
        assert isinstance(b, list)
        return len(a) == len(b) and all(same_data(x, y) for x, y in zip(a, b, strict=True))
    return a == b


def safe_loadable(path: Path) -> bool:
    import yaml

    try:
        yaml.safe_load(path.read_text(encoding="utf-8"))
    except yaml.YAMLError:
        return False
    return True


@pytest.mark.parametrize("parser", ["libyaml", "python"])
def test_reader_gives_what_safe_load_gives(parser: str, monkeypatch: pytest.MonkeyPatch) -> None:
    """On every bundled scenario, every malformed file that SafeLoader parses, and documents
    with every kind of scalar and collection, the strict reader (on libyaml's events and on
    the pure-Python parser's) gives exactly the data of ``yaml.safe_load``."""
    import yaml

    from feint.core import _io

    if parser == "python":
        monkeypatch.setattr(_io, "_new_parser", _io._PythonParser)
    elif not yaml.__with_libyaml__:
        pytest.skip("PyYAML without libyaml")
    files = sorted(bundled_dir().glob("*.yaml")) + [p for p in MALFORMED if safe_loadable(p)]
    texts = [p.read_text(encoding="utf-8") for p in files] + SCALAR_DOCUMENTS
    assert len(files) > 40
    for text in texts:
        try:
            got = _io.load_yaml(text, where="t")
        except FeintError as exc:
            assert "duplicate key" in str(exc) or "aliases" in str(exc), exc
            continue
        assert same_data(got, yaml.safe_load(text)), text
