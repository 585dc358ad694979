"""Analysis of a factor study (thesis §4.1, Tables 4.2–4.7): correlations between factors and
the data each execution recorded, convergence against T_max, and the findings T1 and T2, beside
one agent's bound and, when asked, the exact minimum of Problem 1.

:func:`analyze` writes the tables (Markdown and CSV), the convergence plots, ``findings.json``
and a ``README.md`` into a folder and returns an :class:`AnalysisReport`.
"""

from __future__ import annotations

import functools
import json
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from feint.core._io import write_atomic, write_text_atomic
from feint.core.errors import FeintError
from feint.core.report import Report
from feint.core.scenario import Scenario
from feint.study.sweep import FACTORS, ResultStore

DATA = [
    "candidates",
    "met_endurance",
    "met_spacing",
    "first_feasible",
    "improvements",
    "correlation",
    "converged",
]
LABELS = {
    "candidates": "C_N",
    "met_endurance": "C_Tmax",
    "met_spacing": "C_ΔT",
    "first_feasible": "C_c",
    "improvements": "C_s",
    "correlation": "ρ_ST",
    "converged": "c",
    "budget_seconds": "T_c",
    "spacing": "ΔT",
    "loiter": "t_v",
    "endurance": "T_max",
    "deception_probability": "p_n",
}
BLANK = 0.4


def correlation_table(df: pd.DataFrame) -> pd.DataFrame:
    """Pearson r between every factor (rows) and every recorded quantity (columns); NaN where
    a column is constant in the subset."""
    factors = [f for f in FACTORS if f in df.columns and df[f].nunique() > 1]
    out = pd.DataFrame(index=factors, columns=DATA, dtype=float)
    for f in factors:
        for d in DATA:
            x, y = df[f].to_numpy(float), df[d].to_numpy(float)
            if len(x) > 1 and x.std() > 0 and y.std() > 0:
                out.loc[f, d] = float(np.corrcoef(x, y)[0, 1])
    return out


def _markdown(table: pd.DataFrame, title: str, n: int) -> str:
    cols = [LABELS.get(c, c) for c in table.columns]
    lines = [
        f"### {title} ({n} executions; |r| < {BLANK} blank)",
        "",
        "| factor | " + " | ".join(cols) + " |",
        "|---" * (len(cols) + 1) + "|",
    ]
    for f, row in table.iterrows():
        cells = ["" if (pd.isna(v) or abs(v) < BLANK) else f"{v:.4f}" for v in row]
        lines.append(f"| {LABELS.get(str(f), f)} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def subsets(df: pd.DataFrame) -> list[tuple[str, str, pd.DataFrame]]:
    """The subsets of Tables 4.2–4.7."""
    out = [("table-4-2", "Table 4.2: all executions", df)]
    conv = df[df["converged"] == 1]
    out.append(("table-4-3", "Table 4.3: converged executions", conv))
    if "endurance" in df.columns:
        for k, t in enumerate((2500, 3000, 3500, 4000)):
            out.append(
                (
                    f"table-4-{4 + k}",
                    f"Table 4.{4 + k}: converged, T_max = {t} s",
                    conv[conv["endurance"] == t],
                )
            )
    return out


@dataclass(frozen=True)
class ExactReference(Report):
    """Problem 1 (min–max airborne time, thesis §2.2) solved by MILP on the sweep's scenario:
    the exact minimum that N × T1 is read against."""

    status: str
    objective: float | None
    bound: float | None
    agents: int


def exact_reference(scenario: Scenario, time_limit: float) -> ExactReference:
    """Solve Problem 1 (``milp``, ``objective="time"``) on ``scenario`` within ``time_limit``
    seconds; the status says whether the minimum was proven."""
    from feint.planning.methods import plan

    if isinstance(time_limit, bool) or not isinstance(time_limit, (int, float)) or time_limit <= 0:
        raise FeintError("time_limit", f"must be > 0, got {time_limit!r}")
    res = plan(scenario, "milp", objective="time", time_limit=float(time_limit))
    return ExactReference(str(res.status), res.objective, res.bound, len(scenario.agents))


@dataclass(frozen=True)
class LoiterFindings(Report):
    """T1 and T2 among the executions of one loiter time t_v, beside one agent's bound."""

    loiter: float
    T1: float | None
    T2: float | None
    one_agent_bound: float | None = None


@dataclass(frozen=True)
class Findings(Report):
    """T1, the largest T_max that never converges, and T2, the smallest that always does
    (thesis §4.1), over all executions and per loiter time; the convergence rate per T_max;
    and, when solved, the exact minimum of Problem 1 beside N × T1."""

    convergence_by_T_max: Mapping[float, float]
    T1: float | None
    T2: float | None
    by_loiter: tuple[LoiterFindings, ...] = ()
    exact: ExactReference | None = None
    N_times_T1: float | None = None

    def findings_json(self) -> dict[str, Any]:
        """The content of ``findings.json``: by loiter time as ``"t_v"`` keys, a field left out
        where it was not computed."""
        if not self.convergence_by_T_max:
            return {}
        out: dict[str, Any] = {
            "convergence_by_T_max": dict(self.convergence_by_T_max),
            "T1": self.T1,
            "T2": self.T2,
        }
        if self.by_loiter:
            out["by_loiter"] = {
                f"{v.loiter:g}": {
                    "T1": v.T1,
                    "T2": v.T2,
                    **({} if v.one_agent_bound is None else {"one_agent_bound": v.one_agent_bound}),
                }
                for v in self.by_loiter
            }
        if self.exact is not None:
            out["exact"] = self.exact.to_dict()
            if self.N_times_T1 is not None:
                out["N_times_T1"] = self.N_times_T1
        return out

    def markdown_sections(self) -> list[tuple[str, str]]:
        """The findings as a list under a ``## Findings`` heading."""
        lines = ["## Findings", ""]
        lines.append(f"- T1 (largest T_max that never converges): {self.T1}")
        lines.append(f"- T2 (smallest T_max that always converges): {self.T2}")
        for v in self.by_loiter:
            bound = v.one_agent_bound
            extra = (
                f"; one agent's L(p_r)/v + |V_A| t_v = {bound:.0f} s" if bound is not None else ""
            )
            lines.append(f"- t_v = {v.loiter:g} s: T1 = {v.T1}, T2 = {v.T2}{extra}")
        if self.exact is not None:
            e = self.exact
            lines.append(
                f"- Problem 1 (min–max airborne time, {e.status}): {e.objective} s (bound "
                f"{e.bound}); N × T1 = {self.N_times_T1}"
            )
        return [("", "\n".join(lines))]


def _t1_t2(df: pd.DataFrame) -> tuple[float | None, float | None, dict[float, float]]:
    rate = df.groupby("endurance")["converged"].mean()
    never = [float(t) for t, r in rate.items() if r == 0]
    always = [float(t) for t, r in rate.items() if r == 1]
    return (
        max(never) if never else None,
        min(always) if always else None,
        {float(t): float(r) for t, r in rate.items()},
    )


def one_agent_bound(scenario: Scenario, loiter: float) -> float:
    """The thesis's reading of T1 (§4.1, observation 1): the time for one agent to fly all of
    p_r and loiter at every area of interest, L(p_r) / v + |V_A| · t_v — a lower bound on
    one agent's mission (the flights between them come on top)."""
    nodes = scenario.nodes
    length = sum(
        float(np.hypot(nodes[u][0] - nodes[v][0], nodes[u][1] - nodes[v][1]))
        for u, v in scenario.reference_edges
    )
    return length / scenario.agents[0].speed + len(scenario.areas_of_interest) * loiter


def findings(
    df: pd.DataFrame,
    scenario: Scenario | None = None,
    exact: ExactReference | None = None,
) -> Findings:
    """T1: the largest T_max that never converges; T2: the smallest that always does — over
    all executions and for each loiter time t_v (observation 3 of §4.1 makes t_v the factor
    that moves them), beside :func:`one_agent_bound` when the scenario is given and the exact
    minimum of Problem 1 (:func:`exact_reference`) when given."""
    if "endurance" not in df.columns:
        return Findings({}, None, None, exact=exact)
    t1, t2, rate = _t1_t2(df)
    by: list[LoiterFindings] = []
    if "loiter" in df.columns:
        for tv, grp in df.groupby("loiter"):
            a, b, _ = _t1_t2(grp)
            bound = None if scenario is None else one_agent_bound(scenario, float(tv))
            by.append(LoiterFindings(float(tv), a, b, bound))
    n_t1 = exact.agents * t1 if exact is not None and exact.agents and t1 is not None else None
    return Findings(rate, t1, t2, tuple(by), exact, n_t1)


@dataclass(frozen=True)
class CorrelationTable(Report):
    """One of Tables 4.2–4.7 as written: its file stem, title and executions (the Markdown
    itself is in ``markdown``)."""

    stem: str
    title: str
    executions: int
    markdown: str = field(repr=False)


@dataclass(frozen=True)
class AnalysisReport(Report):
    """What :func:`analyze` found and wrote: the executions analysed, the folder, the tables
    and the findings. Its Markdown is the folder's ``README.md``."""

    executions: int
    out: str
    tables: tuple[CorrelationTable, ...]
    findings: Findings

    def markdown_sections(self) -> list[tuple[str, str]]:
        """The findings, then every table."""
        return [
            ("", self.findings.to_markdown() + "\n\n" + "\n".join(t.markdown for t in self.tables))
        ]

    def summary_lines(self) -> list[str]:
        """The analysis in one line, for the command line."""
        f = self.findings
        return [
            f"{self.executions:,} executions analysed; T1 = {f.T1}, T2 = {f.T2}; "
            f"tables in {self.out}"
        ]


def _write_tables(df: pd.DataFrame, d: Path) -> tuple[CorrelationTable, ...]:
    """Tables 4.2–4.7 of ``df`` (the subsets of at least two executions) as Markdown and CSV."""
    out = []
    for stem, title, sub in subsets(df):
        if len(sub) < 2:
            continue
        table = correlation_table(sub)
        labelled = table.rename(columns=LABELS).rename(index=LABELS)
        write_atomic(d / f"{stem}.csv", labelled.to_csv)
        text = _markdown(table, title, len(sub))
        write_text_atomic(d / f"{stem}.md", text)
        out.append(CorrelationTable(stem, title, len(sub), text))
    return tuple(out)


def _write_plots(df: pd.DataFrame, d: Path) -> None:
    """The convergence rate against T_max, one line per p_n and per ΔT, as PNG."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    for factor, stem in (
        ("deception_probability", "convergence-pn"),
        ("spacing", "convergence-spacing"),
    ):
        if factor not in df.columns or "endurance" not in df.columns:
            continue
        fig, ax = plt.subplots(figsize=(5.5, 3.8))
        for value, grp in df.groupby(factor):
            rate = grp.groupby("endurance")["converged"].mean()
            ax.plot(rate.index, rate.values, marker="o", label=f"{LABELS[factor]} = {value:g}")
        ax.set(
            xlabel="T_max (s)",
            ylabel="convergence rate",
            ylim=(-0.05, 1.05),
            title=f"Convergence against T_max by {LABELS[factor]}",
        )
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
        fig.tight_layout()
        write_atomic(d / f"{stem}.png", functools.partial(fig.savefig, format="png", dpi=90))
        plt.close(fig)


def analyze(
    results: pd.DataFrame | str | Path,
    out: str | Path,
    *,
    scenario: Scenario | None = None,
    exact_time_limit: float | None = None,
) -> AnalysisReport:
    """Write Tables 4.2–4.7 (Markdown and CSV), convergence plots, the findings
    (``findings.json``) and a ``README.md`` of a factor study into the folder ``out``.

    Parameters
    ----------
    results : DataFrame or path
        The executions (:meth:`feint.study.sweep.ResultStore.read`), or their results folder.
    out : path
        The folder to write; made if missing.
    scenario : Scenario or None
        The sweep's scenario: one agent's bound per loiter time beside T1.
    exact_time_limit : float or None
        Also solve Problem 1 on ``scenario`` (:func:`exact_reference`) within this many seconds.

    Raises
    ------
    FeintError
        ``exact_time_limit`` without ``scenario``, or a results folder without results.
    """
    df = results if isinstance(results, pd.DataFrame) else ResultStore(results).read()
    exact = None
    if exact_time_limit is not None:
        if scenario is None:
            raise FeintError("scenario", "the sweep's scenario is needed to solve Problem 1 on it")
        if isinstance(exact_time_limit, bool) or not exact_time_limit > 0:
            raise FeintError("exact_time_limit", f"must be > 0, got {exact_time_limit!r}")
        exact = exact_reference(scenario, exact_time_limit)
    d = Path(out)
    d.mkdir(parents=True, exist_ok=True)
    tables = _write_tables(df, d)
    _write_plots(df, d)
    found = findings(df, scenario, exact)
    write_text_atomic(d / "findings.json", json.dumps(found.findings_json(), indent=2) + "\n")
    report = AnalysisReport(len(df), str(out), tables, found)
    write_text_atomic(d / "README.md", report.to_markdown())
    return report
