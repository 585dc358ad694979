"""feint.evaluation.compare: plans side by side from the one checker and the one metric, as a
typed report that renders itself (CSV, Markdown, text)."""

from __future__ import annotations

import csv
import io
import json
from dataclasses import replace

import pytest

from feint.core.scenario import Scenario
from feint.evaluation.check import check_plan
from feint.evaluation.compare import COLUMNS, compare_plans
from feint.evaluation.metrics import correlations
from tests.conftest import make_plan
from tests.evaluation.test_check import valid_plan


def test_rows_are_what_the_checker_and_the_metric_find(cross: Scenario) -> None:
    """The cross's valid plan, and the same plan flagged infeasible with a solver record: one
    row each, in order, named as given; the checker's verdict, margin and airborne time, the
    metric's correlation, and what the method's record says (none where it says nothing)."""
    good = valid_plan(cross)
    flagged = replace(good, feasible=False, solver={"status": "feasible", "objective": 72.5})
    report = compare_plans(cross, [good, flagged], ["good", "flagged"])
    a, b = report.rows
    assert (a.plan, b.plan) == ("good", "flagged")
    assert a.valid and not b.valid
    check = check_plan(cross, good)
    assert a.spacing_margin_s == pytest.approx(check.spacing_margin)
    assert a.max_airborne_s == pytest.approx(max(check.airborne))
    assert a.correlation == correlations(cross, good)[0]
    assert (a.status, a.objective, a.bound, a.wall_s) == ("", None, None, None)
    assert (b.status, b.objective) == ("feasible", 72.5)
    assert report.scenario == "cross"
    assert compare_plans(cross, [good]).rows[0].plan == "plan1"


def test_the_report_renders_itself(cross: Scenario) -> None:
    """CSV under the header of COLUMNS (empty cells for none), a Markdown table (– for none,
    NO for false), a plain-text table titled with the scenario, and JSON by field."""
    good = valid_plan(cross)
    bad = make_plan(cross, [[("H", 0, 0), ("W", 10, 10), ("H", 20, 20)]])
    report = compare_plans(cross, [good, bad], ["good", "bad"])
    rows = list(csv.DictReader(io.StringIO(report.to_csv())))
    assert list(rows[0]) == list(COLUMNS)
    assert rows[0]["plan"] == "good" and rows[0]["valid"] == "True" and rows[0]["objective"] == ""
    assert rows[1]["valid"] == "False" and rows[1]["spacing_margin_s"] == ""
    md = report.to_markdown().splitlines()
    assert md[0] == "| " + " | ".join(COLUMNS) + " |"
    assert md[2].startswith("| good | manual |  | – | – | – |") and md[2].endswith(" | yes |")
    assert md[3].endswith(" | NO |")
    text = report.to_text().splitlines()
    assert text[0] == "cross: 2 plans" and text[1].split() == list(COLUMNS)
    assert text[3].split()[0] == "good" and text[4].split()[-1] == "NO"
    d = json.loads(report.to_json())
    assert d["scenario"] == "cross" and d["rows"][1]["valid"] is False
