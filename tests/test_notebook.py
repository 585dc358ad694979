"""The exact-vs-randomized notebook runs end to end (nbclient), with a small budget."""

from __future__ import annotations

import os
from pathlib import Path

import nbformat
from nbclient import NotebookClient

NOTEBOOK = Path(__file__).resolve().parents[1] / "experiments" / "exact-vs-randomized.ipynb"


def test_notebook_is_stored_without_outputs() -> None:
    nb = nbformat.read(NOTEBOOK, as_version=4)
    assert all(not c.get("outputs") for c in nb.cells if c.cell_type == "code")


def test_notebook_runs(tmp_path: Path) -> None:
    nb = nbformat.read(NOTEBOOK, as_version=4)
    os.environ["FEINT_NOTEBOOK_BUDGET"] = os.environ.get("FEINT_NOTEBOOK_BUDGET", "6")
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
    assert "| milp time | milp |" in text
    assert (tmp_path / "charles-river-milp.png").exists()
    assert "Who is fooled: Algorithm 3.1 as written flies the reference alone" in text
    assert "score disclosure" in text and "score thesis" in text
