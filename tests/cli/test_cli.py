"""The command line (docs/formats.md §4): exit codes, one-line errors, nothing written half-way."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

import feint
from tests.conftest import run_cli

run = run_cli


def test_version_and_lists(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(["--version"], capsys)
    assert code == 0 and "0.1.0" in out
    code, out, _ = run(["scenarios"], capsys)
    assert code == 0 and out.count("\n") == 8 and "toy-hexagon" in out and "helsinki" in out
    code, out, _ = run(["methods"], capsys)
    assert code == 0 and "randomized" in out and "game" in out
    assert "milp" in out and "game" in out and "[one agent type]" in out.splitlines()[-1]


def test_plan_then_check(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    plan = tmp_path / "plan.json"
    code, _, err = run(
        ["plan", "urban-sample", "--iterations", "100000", "--seed", "4", "-o", str(plan)], capsys
    )
    assert code == 0, err
    assert "candidates 100000" in err and "correlation" in err
    data = json.loads(plan.read_text())
    assert data["format"] == "feint-plan/1" and data["feasible"] is True
    assert data["solver"]["candidates"] == 100000
    code, out, err = run(["check", "urban-sample", str(plan)], capsys)
    assert code == 0 and out == "" and "valid: 0 violations" in err


def test_plan_to_stdout(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(["plan", "toy-game", "--iterations", "100"], capsys)
    assert code == 0 and json.loads(out)["scenario"] == "toy-game"


def test_check_lists_violations(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    plan = tmp_path / "plan.json"
    run(["plan", "toy-game", "--iterations", "100", "-o", str(plan)], capsys)
    data = json.loads(plan.read_text())
    data["agents"][0]["waypoints"][1]["arrive"] = 0.1
    plan.write_text(json.dumps(data))
    code, out, _ = run(["check", "toy-game", str(plan)], capsys)
    assert code == 1 and "speed: uav1: leg s->" in out and "flag:" in out


def test_check_knows_the_fleet(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A plan made with --agents 5 for toy-game's fleet of one records that fleet, and feint
    check refuses it (exit 1, a fleet violation naming --agents 5) unless given --agents 5."""
    plan = tmp_path / "plan.json"
    code, _, err = run(
        ["plan", "toy-game", "--agents", "5", "--iterations", "100", "-o", str(plan)], capsys
    )
    assert code == 0, err
    assert json.loads(plan.read_text())["fleet"] == {"count": 5, "speed": 1.0, "endurance": 4.0}
    code, out, err = run(["check", "toy-game", str(plan)], capsys)
    assert code == 1 and "INVALID" in err
    assert out.splitlines() == [
        "fleet: plan flies 5 agents, the scenario's fleet has 1 (check with --agents 5)",
        "flag: feasible is true but rules are broken",
    ]
    code, out, err = run(["check", "toy-game", str(plan), "--agents", "5"], capsys)
    assert code == 0 and out == "" and "valid: 0 violations" in err
    code, _, err = run(["check", "toy-game", str(plan), "--agents", "0"], capsys)
    assert code == 2 and err.count("\n") == 1 and "agents.count" in err


def test_no_plan_found_exits_3(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    sc = tmp_path / "tight.yaml"
    malformed = Path(__file__).resolve().parents[1] / "core" / "malformed"
    text = (malformed / "negative-speed.yaml").read_text()
    sc.write_text(
        text.replace("speed: -13.5", "speed: 13.5").replace("endurance: 4800", "endurance: 10")
    )
    out = tmp_path / "plan.json"
    code, _, err = run(["plan", str(sc), "--iterations", "1000", "-o", str(out)], capsys)
    assert code == 3 and "no feasible plan" in err
    assert not out.exists()


@pytest.mark.parametrize(
    "argv, field",
    [
        (["plan", "tests/core/malformed/negative-speed.yaml"], "agents.speed"),
        (["plan", "toy-game", "--iterations", "0"], "--iterations"),
        (["plan", "toy-game", "--time-limit", "-1"], "--time-limit"),
        (["plan", "toy-game", "--iterations", "5", "--time-limit", "1"], "--iterations"),
        (["plan", "toy-game", "--method", "magic"], "--method"),
        (["plan", "toy-game", "--agents", "0"], "agents.count"),
        (["plan", "toy-game", "--seed", "x"], "--seed"),
        (["check", "toy-game", "no-such-plan.json"], "plan: file not found"),
        (["plan", "no-such-scenario"], "scenario"),
        (["plan", "toy-game", "--write-model", "m.mps"], "--write-model: method 'randomized'"),
        (["plan", "toy-game", "--method", "milp", "--write-model", "m.pb"], "--write-model"),
        (["plan", "toy-game", "--method", "cpsat", "--write-model", "m.lp"], "--write-model"),
        (["plan", "toy-game", "--method", "milp", "--write-model", "no/m.mps"], "folder"),
    ],
)
def test_bad_input_is_one_line_exit_2(
    argv: list[str],
    field: str,
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.chdir(Path(__file__).resolve().parents[2])
    out_file = tmp_path / "never.json"
    code, _out, err = run([*argv, *(["-o", str(out_file)] if argv[0] == "plan" else [])], capsys)
    assert code == 2
    assert err.count("\n") == 1 and err.startswith("feint: error: ") and field in err
    assert not out_file.exists()
    if "--write-model" in argv:
        assert not Path(argv[argv.index("--write-model") + 1]).exists()


def test_malformed_plan_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "bad.json"
    bad.write_text(
        '{"format": "feint-plan/1", "scenario": "toy-game", "method": "x", '
        '"feasible": true, "agents": [{"name": "a", "waypoints": [{"node": "s"}]}]}'
    )
    code, _, err = run(["check", "toy-game", str(bad)], capsys)
    assert code == 2 and "plan.agents[0].waypoints[0].x: required field is missing" in err


def test_plan_of_another_format(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A plan file of another format is refused naming the plan's format (not the
    scenario's), by the library and by feint check."""
    from feint.core.errors import FeintError
    from feint.core.plan import plan_from_dict, read_plan

    plan = tmp_path / "plan.json"
    run(["plan", "toy-game", "--iterations", "100", "-o", str(plan)], capsys)
    data = json.loads(plan.read_text())
    plan_from_dict(data)
    data["format"] = "x"
    plan.write_text(json.dumps(data))
    expect = "plan.format: expected 'feint-plan/1', got 'x'"
    with pytest.raises(FeintError, match=re.escape(expect)):
        read_plan(plan)
    code, out, err = run(["check", "toy-game", str(plan)], capsys)
    assert code == 2 and out == "" and err == f"feint: error: {expect}\n"


def test_alias_bomb_exits_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """feint plan on a "billion laughs" scenario exits 2 with one line naming the first
    anchor (that nothing is built from it is test_scenario's test)."""
    from tests.core.test_scenario import alias_bomb

    bomb = tmp_path / "bomb.yaml"
    bomb.write_text(alias_bomb())
    code, out, err = run(["plan", str(bomb), "--iterations", "10"], capsys)
    assert code == 2 and out == ""
    assert err == (
        "feint: error: scenario: YAML aliases and anchors are not allowed (line 4, column 5)\n"
    )


def test_console_script_runs() -> None:
    """The installed entry point, in a real process: a malformed scenario gives exit 2 and a
    single line, no traceback."""
    proc = subprocess.run(
        [sys.executable, "-m", "feint.cli", "plan", "tests/core/malformed/yaml-syntax.yaml"],
        capture_output=True,
        text=True,
        cwd=Path(__file__).resolve().parents[2],
        check=False,
    )
    assert proc.returncode == 2
    assert proc.stderr.strip().count("\n") == 0 and "YAML syntax error" in proc.stderr


def test_exact_methods_exit_codes(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """milp/cpsat plans exit 0 and pass feint check; a proven-infeasible mission exits 4 and
    writes nothing; --subtours none (Fig 2-19) exits 3 naming the subtours."""
    for method in ("milp", "cpsat", "recursive", "exhaustive"):
        out = tmp_path / f"{method}.json"
        code, _, err = run(
            ["plan", "fig-2-13", "--method", method, "--objective", "time", "-o", str(out)], capsys
        )
        assert code == 0, (method, err)
        code, _, _ = run(["check", "fig-2-13", str(out)], capsys)
        assert code == 0, method
    out = tmp_path / "sum.json"
    code, _, err = run(
        ["plan", "fig-2-13", "--method", "milp", "--sum-bound", "-o", str(out)], capsys
    )
    assert code == 0, err
    assert json.loads(out.read_text())["solver"]["sum_phase"]["termination"] == "optimal"
    code, _, _ = run(["check", "fig-2-13", str(out)], capsys)
    assert code == 0
    tight = tmp_path / "tight.yaml"
    text = (Path(__file__).resolve().parents[2] / "scenarios" / "toy-game.yaml").read_text()
    tight.write_text(text.replace("endurance: 4", "endurance: 1.5"))
    out = tmp_path / "none.json"
    for method in ("milp", "cpsat"):
        code, _, err = run(["plan", str(tight), "--method", method, "-o", str(out)], capsys)
        assert code == 4 and "proven infeasible" in err and not out.exists()
    code, _, err = run(
        [
            "plan",
            "charles-river",
            "--method",
            "milp",
            "--subtours",
            "none",
            "-o",
            str(out),
        ],
        capsys,
    )
    assert code == 3 and "subtours" in err and not out.exists()


def test_write_model(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """--write-model writes the solver's model beside the plan, and nothing else is left in
    the folder (no temporary file)."""
    for method, name in (("milp", "m.mps"), ("milp", "m.lp"), ("cpsat", "m.pbtxt")):
        model = tmp_path / name
        argv = ["plan", "fig-2-13", "--method", method, "--write-model", str(model)]
        code, _, err = run([*argv, "-o", str(tmp_path / "p.json")], capsys)
        assert code == 0, err
        assert f"model written to {model}" in err and model.stat().st_size > 1000
    assert sorted(p.name for p in tmp_path.iterdir()) == ["m.lp", "m.mps", "m.pbtxt", "p.json"]
    head = (tmp_path / "m.mps").read_text().splitlines()
    assert any(line.startswith("NAME") and "model-2.2-cost-cuts" in line for line in head)


_CHECK_RUNNER = """
import sys
from feint.cli import main
try:
    main(["check", "urban-sample", sys.argv[1]])
except SystemExit as stop:
    print("exit", stop.code, "numba" in sys.modules, "feint._kernels._pure_spacing" in sys.modules)
"""


def test_check_of_two_agents_does_not_load_numba(tmp_path: Path) -> None:
    """feint check of a two-agent plan, in a fresh process, tests the spacing in plain Python
    without importing numba: the golden urban plan is valid (exit 0), and with its second agent
    replaced by the first flown 7.5 s later it breaks the 60-s spacing (exit 1)."""
    golden = Path(__file__).parents[1] / "golden" / "anneal-urban.json"
    data = json.loads(golden.read_text())
    first = data["agents"][0]
    late = [
        {**w, "arrive": w["arrive"] + 7.5, "depart": w["depart"] + 7.5} for w in first["waypoints"]
    ]
    data["agents"][1] = {**first, "name": "uav2", "waypoints": late}
    broken = tmp_path / "broken.json"
    broken.write_text(json.dumps(data))
    src = str(Path(feint.__file__).parents[1])
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([src, os.environ.get("PYTHONPATH", "")])}
    for plan, code in ((golden, 0), (broken, 1)):
        proc = subprocess.run(
            [sys.executable, "-c", _CHECK_RUNNER, str(plan)],
            capture_output=True, text=True, env=env, check=True,
        )  # fmt: skip
        assert proc.stdout.splitlines()[-1] == f"exit {code} False True", proc.stderr
        assert ("spacing: uav1: and uav2 share" in proc.stdout) == (code == 1)
