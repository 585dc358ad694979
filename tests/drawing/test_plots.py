"""Figures and the comparison table: every bundled scenario renders with plans of two methods;
the images are not blank and the legends name the routes."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pytest

from feint.cli import main
from feint.core.errors import FeintError
from feint.core.scenario import load_scenario
from feint.drawing.figures import image_format, write_figure
from feint.drawing.plots import legend_labels, plot_observations, plot_plan, plot_subtours
from feint.evaluation.compare import compare_plans
from feint.planning.exact.milp import solve_milp
from feint.planning.methods import plan

SECOND_METHOD = {
    "toy-game": "milp",
    "fig-2-13": "exhaustive",
    "charles-river": "recursive",
    "urban-sample": "randomized",
    "flight-field": "milp",
    "toy-hexagon": "game",
}


def _plans(name: str):  # type: ignore[no-untyped-def]
    sc = load_scenario(name)
    first = plan(sc, "randomized", iterations=20_000, seed=3, workers=1).plan
    other_method = SECOND_METHOD[name]
    # budgets of candidates, or none: the exact methods prove these small ones optimal, so
    # that no plan here depends on the machine's speed
    kw: dict[str, object] = (
        {"seed": 4, "iterations": 20_000} if other_method == "randomized" else {}
    )
    if other_method == "milp":
        kw["objective"] = "time"
    second = plan(sc, other_method, **kw).plan
    assert first is not None and second is not None
    return sc, [first, second]


def _not_blank(fig) -> bool:  # type: ignore[no-untyped-def]
    fig.canvas.draw()
    img = np.asarray(fig.canvas.buffer_rgba())[..., :3].astype(float)
    return bool(img.std() > 5.0 and (img < 200).mean() > 0.01)


@pytest.mark.parametrize("name", sorted(SECOND_METHOD))
def test_figures_render_for_every_scenario(name: str) -> None:
    sc, plans = _plans(name)
    for p in plans:
        fig = plot_plan(sc, p, windows=3)
        assert _not_blank(fig)
        assert len(fig.axes) == 8
        routes = {n for n, _ in sc.routes()}
        labels = " ".join(legend_labels(fig.axes[4]))
        assert all(r in labels for r in routes), (labels, routes)
        plt.close(fig)


def test_observation_legend_carries_correlations() -> None:
    sc, plans = _plans("urban-sample")
    ax = plot_observations(sc, plans[0])
    ax.legend()
    labels = legend_labels(ax)
    assert any(lbl.startswith("reference (ρ = ") for lbl in labels)
    plt.close(ax.figure)


def test_subtours_are_circled() -> None:
    """Fig 2-19: the cycles of --subtours none drawn on the plan."""
    sc = load_scenario("charles-river")
    res = solve_milp(sc, objective="cost", subtours="none")  # proved: no time limit to meet
    cycles = [c for per in res.solver["subtours_found"] for c in per]
    assert res.plan is None and res.draft is not None and cycles
    fig = plot_plan(sc, res.draft, cycles=cycles)
    patches = fig.axes[0].patches
    assert len(patches) == len(cycles)
    ax = plot_subtours(sc, cycles)
    ax.legend()
    assert "subtours" in legend_labels(ax)
    plt.close("all")


@pytest.mark.parametrize("fmt", ["png", "svg", "pdf"])
def test_plot_command(fmt: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    p = tmp_path / "plan.json"
    with pytest.raises(SystemExit) as e:
        main(["plan", "flight-field", "--iterations", "20000", "-o", str(p)])
    assert e.value.code == 0
    out = tmp_path / f"fig.{fmt}"
    with pytest.raises(SystemExit) as e:
        main(["plot", "flight-field", str(p), "-o", str(out), "--windows", "2"])
    assert e.value.code == 0
    head = out.read_bytes()[:8]
    assert {"png": b"\x89PNG", "svg": b"<?xml", "pdf": b"%PDF"}[fmt] in head
    capsys.readouterr()


def test_the_image_format_is_guessed_once(tmp_path: Path) -> None:
    """The format given, else the file's suffix, else png; anything else is refused naming the
    parameter at fault, before a file is written."""
    assert image_format("a.SVG") == "svg" and image_format("a") == "png"
    assert image_format("a.png", "pdf") == "pdf"
    with pytest.raises(FeintError) as info:
        image_format("a.jpg")
    assert info.value.field == "path" and "'jpg'" in info.value.detail
    with pytest.raises(FeintError) as info:
        image_format("a.png", "gif", field="plot_file")
    assert info.value.field == "fmt"
    with pytest.raises(FeintError) as info:
        image_format("a.jpg", field="plot_file")
    assert info.value.field == "plot_file"
    fig = plt.figure()
    fig.add_subplot().plot([0, 1], [0, 1])
    out = write_figure(fig, tmp_path / "line", "svg")
    assert out.read_bytes().startswith(b"<?xml") and list(tmp_path.iterdir()) == [out]
    with pytest.raises(FeintError) as info:
        write_figure(fig, tmp_path / "no" / "such" / "line.png")
    assert info.value.field == "path" and "cannot write" in info.value.detail
    plt.close(fig)


def test_plot_refuses_bad_options(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A bad window count or image format is one line, exit 2, and no file."""
    sc, plans = _plans("toy-game")
    with pytest.raises(FeintError) as info:
        plot_plan(sc, plans[0], windows=0)
    assert info.value.field == "windows"
    f = tmp_path / "p.json"
    f.write_text(plans[0].to_json())
    for extra, out in (
        (["--windows", "0"], tmp_path / "x.png"),
        ([], tmp_path / "x.jpg"),
    ):
        with pytest.raises(SystemExit) as e:
            main(["plot", "toy-game", str(f), "-o", str(out), *extra])
        err = capsys.readouterr().err
        assert e.value.code == 2 and len(err.strip().splitlines()) == 1, err
        assert not out.exists()


def test_compare_table(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    sc, plans = _plans("charles-river")
    report = compare_plans(sc, plans, ["rand", "rec"])
    assert [r.method for r in report.rows] == ["randomized", "recursive"]
    assert all(r.valid for r in report.rows)
    assert report.rows[0].correlation == plans[0].metrics["correlation"]
    assert "| rand | randomized |" in report.to_markdown()
    assert report.to_csv().splitlines()[0].startswith("plan,method,status")
    files = []
    for k, p in enumerate(plans):
        f = tmp_path / f"p{k}.json"
        f.write_text(p.to_json())
        files.append(str(f))
    with pytest.raises(SystemExit) as e:
        main(["compare", "charles-river", *files, "--csv"])
    assert e.value.code == 0
    out = capsys.readouterr().out
    assert out.count("\n") == 3 and "recursive" in out
    with pytest.raises(SystemExit) as e:
        main(["compare", "charles-river", *files])
    assert e.value.code == 0 and "charles-river: 2 plans" in capsys.readouterr().out


def test_plot_refuses_foreign_plan(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    _sc, plans = _plans("toy-game")
    f = tmp_path / "p.json"
    f.write_text(plans[0].to_json())
    with pytest.raises(SystemExit) as e:
        main(["plot", "flight-field", str(f), "-o", str(tmp_path / "x.png")])
    assert e.value.code == 2
    assert "plan: is not a plan of flight-field; nothing to draw" in capsys.readouterr().err
