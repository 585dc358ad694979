"""The exact-vs-randomized notebook runs end to end (nbclient), on small budgets.

Its randomized plans run on an iteration budget (``FEINT_NOTEBOOK_ITERATIONS``), so what they
show is a function of their seeds alone; its exact solves get one second each
(``FEINT_NOTEBOOK_BUDGET``), and nothing asserted here depends on what they find in it."""

from __future__ import annotations

import re
from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient

NOTEBOOK = Path(__file__).resolve().parents[2] / "experiments" / "exact-vs-randomized.ipynb"


def test_notebook_is_stored_without_outputs() -> None:
    nb = nbformat.read(NOTEBOOK, as_version=4)
    assert all(not c.get("outputs") for c in nb.cells if c.cell_type == "code")


def test_notebook_runs(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    nb = nbformat.read(NOTEBOOK, as_version=4)
    monkeypatch.setenv("FEINT_NOTEBOOK_BUDGET", "1")
    # 50,000 candidates per compared plan and 5,000 per plan of the live game
    monkeypatch.setenv("FEINT_NOTEBOOK_ITERATIONS", "50000")
    client = NotebookClient(
        nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}
    )
    client.execute()
    text = "".join(
        o.get("text", "") + str(o.get("data", {}).get("text/markdown", ""))
        for c in nb.cells
        if c.cell_type == "code"
        for o in c.get("outputs", [])
    )
    assert "Pure strategy" in text and "Mixed strategy" in text
    assert "| randomized seed 1 | randomized |" in text
    assert "seeds 1 and 2 give different plans (different waypoints)" in text
    assert (tmp_path / "charles-river-exact.png").exists()
    assert "score disclosure" in text and "score thesis" in text
    # charles-river: Algorithm 3.1's best plans fly the reference alone, the default planner's
    # every route (coverage at chance 1/7)
    found = re.search(
        r"Who is fooled: Algorithm 3.1 as written (.+?) \(the coverage observer's success "
        r"(\d+\.\d+)\); flying every route brings it to (\d+\.\d+), chance being (\d+\.\d+)",
        text,
    )
    assert found is not None
    verdict, thesis, disclosure, chance = found.groups()
    assert verdict == "gives the reference away" and float(thesis) > 0.5
    assert float(disclosure) == pytest.approx(float(chance), abs=1e-3)
    assert "| charles-river | randomized |" in text  # the stored who-is-fooled table
    # the game of §3.2: Game One 7/8 at q = 1/2, Game Four 11/16, Game Two 1/2
    assert "q = 0.5: 0.875, 0.6875, 0.5" in text and "q = 1: 1, 1, 0.5" in text
    assert (tmp_path / "game-values.png").exists()
