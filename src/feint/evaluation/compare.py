"""Side-by-side comparison of plans, all from the one checker and the one metric.

>>> from feint.core.scenario import load_scenario
>>> from feint.core.plan import Plan
>>> sc = load_scenario("toy-game")
>>> report = compare_plans(sc, [Plan(sc.name, "manual", agents=())], ["empty"])
>>> [(r.plan, r.valid) for r in report.rows]
[('empty', False)]
>>> report.to_csv().splitlines()[0]
'plan,method,status,objective,bound,gap,max_airborne_s,max_cost,correlation,spacing_margin_s,wall_s,valid'
"""

from __future__ import annotations

import csv
import dataclasses
import io
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from feint.core.graph import build_graph
from feint.core.plan import Plan
from feint.core.report import Report, markdown_table
from feint.core.scenario import Scenario
from feint.evaluation.check import check_plan
from feint.evaluation.metrics import correlations, route_costs


@dataclass(frozen=True)
class ComparedPlan:
    """One plan of a comparison: what its method reports (status, objective, bound, gap, wall
    time; None where it reports none) and what the checker and the metric find (the largest
    airborne time and route cost, the correlation, the spacing margin, and whether it is
    valid)."""

    plan: str
    method: str
    status: str
    objective: float | None
    bound: float | None
    gap: float | None
    max_airborne_s: float
    max_cost: float | None
    correlation: float
    spacing_margin_s: float | None
    wall_s: float | None
    valid: bool


#: The columns of a comparison, in order.
COLUMNS: tuple[str, ...] = tuple(f.name for f in dataclasses.fields(ComparedPlan))


def markdown_cell(v: Any, *, false: str = "NO") -> str:
    """A value in a Markdown table: – for none (or NaN), yes / ``false`` for booleans, four
    significant digits for floats.

    Examples
    --------
    >>> [markdown_cell(v) for v in (None, True, False, 0.123456, "milp")]
    ['–', 'yes', 'NO', '0.1235', 'milp']
    """
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "–"
    if isinstance(v, bool):
        return "yes" if v else false
    if isinstance(v, float):
        return f"{v:.4g}"
    return str(v)


@dataclass(frozen=True)
class PlanComparison(Report):
    """The plans of one scenario side by side (:func:`compare_plans`), one row per plan."""

    scenario: str
    rows: tuple[ComparedPlan, ...]

    def cells(self) -> list[list[str]]:
        """Each row's cells as text (:func:`markdown_cell`), in :data:`COLUMNS` order."""
        return [[markdown_cell(getattr(r, c)) for c in COLUMNS] for r in self.rows]

    def markdown_sections(self) -> list[tuple[str, str]]:
        """One table, a row per plan."""
        return [("", markdown_table(COLUMNS, self.cells()))]

    def to_csv(self) -> str:
        """The rows as CSV under a header of :data:`COLUMNS` (an empty cell for none)."""
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\r\n")
        w.writerow(COLUMNS)
        for r in self.rows:
            w.writerow(["" if (v := getattr(r, c)) is None else v for c in COLUMNS])
        return buf.getvalue()

    def to_text(self) -> str:
        """A plain-text table for a terminal, titled with the scenario and the plan count."""
        table = [list(COLUMNS), *self.cells()]
        widths = [max(len(row[k]) for row in table) for k in range(len(COLUMNS))]
        lines = ["  ".join(c.ljust(w) for c, w in zip(row, widths)).rstrip() for row in table]
        lines.insert(1, "  ".join("-" * w for w in widths))
        n = len(self.rows)
        return "\n".join([f"{self.scenario}: {n} plan{'s' * (n != 1)}", *lines])


def compare_plans(
    scenario: Scenario, plans: Sequence[Plan], names: Sequence[str] | None = None
) -> PlanComparison:
    """One row per plan: what its method reports (status, objective, bound, gap, wall time) and
    what the checker and the metric find (airborne time, cost, correlation, spacing, valid).

    Parameters
    ----------
    scenario : Scenario
        The scenario every plan is checked and scored on (its graph is built once).
    plans : sequence of Plan
        The plans, in the order of the rows.
    names : sequence of str, optional
        A name per plan (default ``plan1``, ``plan2``, …).
    """
    graph = build_graph(scenario)
    rows = []
    for k, p in enumerate(plans):
        report = check_plan(scenario, p, graph)
        known = not any(v.kind == "node" for v in report.violations)
        corr, _ = correlations(scenario, p, graph)
        costs = route_costs(scenario, p, graph) if known else []
        s = p.solver
        rows.append(
            ComparedPlan(
                plan=names[k] if names else f"plan{k + 1}",
                method=p.method,
                status=s.get("status", ""),
                objective=s.get("objective"),
                bound=s.get("bound"),
                gap=s.get("gap"),
                max_airborne_s=max(report.airborne, default=0.0),
                max_cost=max(costs) if costs else None,
                correlation=corr,
                spacing_margin_s=None
                if math.isinf(report.spacing_margin)
                else report.spacing_margin,
                wall_s=s.get("wall_s"),
                valid=report.valid,
            )
        )
    return PlanComparison(scenario.name, tuple(rows))


__all__ = ["COLUMNS", "ComparedPlan", "PlanComparison", "compare_plans", "markdown_cell"]
