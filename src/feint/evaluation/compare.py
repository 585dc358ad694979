"""Side-by-side comparison of plans, all from the one checker and the one metric."""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Sequence
from typing import Any

from feint.core.graph import build_graph
from feint.core.plan import Plan
from feint.core.scenario import Scenario
from feint.evaluation.check import check_plan
from feint.evaluation.metrics import correlations, route_costs

COLUMNS = [
    "plan",
    "method",
    "status",
    "objective",
    "bound",
    "gap",
    "max_airborne_s",
    "max_cost",
    "correlation",
    "spacing_margin_s",
    "wall_s",
    "valid",
]


def compare_plans(
    scenario: Scenario, plans: Sequence[Plan], names: Sequence[str] | None = None
) -> list[dict[str, Any]]:
    """One row per plan: what its method reports (status, objective, bound, gap, wall time) and
    what the checker and the metric find (airborne time, cost, correlation, spacing, valid)."""
    g = build_graph(scenario)
    rows = []
    for k, p in enumerate(plans):
        report = check_plan(scenario, p, g)
        known = not any(v.kind == "node" for v in report.violations)
        corr, _ = correlations(scenario, p, g)
        costs = route_costs(scenario, p, g) if known else []
        s = p.solver
        rows.append(
            {
                "plan": names[k] if names else f"plan{k + 1}",
                "method": p.method,
                "status": s.get("status", ""),
                "objective": s.get("objective"),
                "bound": s.get("bound"),
                "gap": s.get("gap"),
                "max_airborne_s": max(report.airborne, default=0.0),
                "max_cost": max(costs, default=None) if costs else None,
                "correlation": corr,
                "spacing_margin_s": None
                if math.isinf(report.spacing_margin)
                else report.spacing_margin,
                "wall_s": s.get("wall_s"),
                "valid": report.valid,
            }
        )
    return rows


def markdown_cell(v: Any, *, false: str = "NO") -> str:
    """A value in a Markdown table: – for none (or NaN), yes / ``false`` for booleans, four
    significant digits for floats."""
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "–"
    if isinstance(v, bool):
        return "yes" if v else false
    if isinstance(v, float):
        return f"{v:.4g}"
    return str(v)


def to_markdown(rows: list[dict[str, Any]]) -> str:
    out = ["| " + " | ".join(COLUMNS) + " |", "|" + "---|" * len(COLUMNS)]
    out += ["| " + " | ".join(markdown_cell(r[c]) for c in COLUMNS) + " |" for r in rows]
    return "\n".join(out) + "\n"


def to_csv(rows: list[dict[str, Any]]) -> str:
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=COLUMNS)
    w.writeheader()
    for r in rows:
        w.writerow({c: "" if r[c] is None else r[c] for c in COLUMNS})
    return buf.getvalue()
