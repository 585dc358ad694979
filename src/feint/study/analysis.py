"""Analysis of a factor study (thesis §4.1, Tables 4.2–4.7): correlations between factors and
the data each execution recorded, convergence against T_max, and the findings T1 and T2."""

from __future__ import annotations

import functools
import json
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from feint.core._io import write_atomic, write_text_atomic
from feint.core.scenario import Scenario
from feint.study.sweep import FACTORS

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


def findings(df: pd.DataFrame, scenario: Scenario | None = None) -> dict[str, Any]:
    """T1: the largest T_max that never converges; T2: the smallest that always does — over
    all executions and for each loiter time t_v (observation 3 of §4.1 makes t_v the factor
    that moves them), beside :func:`one_agent_bound` when the scenario is given."""
    if "endurance" not in df.columns:
        return {}
    t1, t2, rate = _t1_t2(df)
    out: dict[str, Any] = {"convergence_by_T_max": rate, "T1": t1, "T2": t2}
    if "loiter" in df.columns:
        by: dict[str, Any] = {}
        for tv, grp in df.groupby("loiter"):
            a, b, _ = _t1_t2(grp)
            by[f"{float(tv):g}"] = {"T1": a, "T2": b}
            if scenario is not None:
                by[f"{float(tv):g}"]["one_agent_bound"] = one_agent_bound(scenario, float(tv))
        out["by_loiter"] = by
    return out


def analyze(
    df: pd.DataFrame,
    out: str | Path,
    exact: dict[str, Any] | None = None,
    scenario: Scenario | None = None,
) -> dict[str, Any]:
    """Write Tables 4.2–4.7 (Markdown and CSV), convergence plots and the findings."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    d = Path(out)
    d.mkdir(parents=True, exist_ok=True)
    md = []
    for stem, title, sub in subsets(df):
        if len(sub) < 2:
            continue
        table = correlation_table(sub)
        labelled = table.rename(columns=LABELS).rename(index=LABELS)
        write_atomic(d / f"{stem}.csv", labelled.to_csv)
        text = _markdown(table, title, len(sub))
        write_text_atomic(d / f"{stem}.md", text)
        md.append(text)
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
    found = findings(df, scenario)
    if exact:
        found["exact"] = exact
        if found.get("T1") is not None and exact.get("agents"):
            found["N_times_T1"] = exact["agents"] * found["T1"]
    write_text_atomic(d / "findings.json", json.dumps(found, indent=2) + "\n")
    summary = ["## Findings", ""]
    summary.append(f"- T1 (largest T_max that never converges): {found.get('T1')}")
    summary.append(f"- T2 (smallest T_max that always converges): {found.get('T2')}")
    for tv, v in found.get("by_loiter", {}).items():
        bound = v.get("one_agent_bound")
        extra = f"; one agent's L(p_r)/v + |V_A| t_v = {bound:.0f} s" if bound is not None else ""
        summary.append(f"- t_v = {tv} s: T1 = {v['T1']}, T2 = {v['T2']}{extra}")
    if exact:
        summary.append(
            f"- Problem 1 (min–max airborne time, {exact.get('status')}): "
            f"{exact.get('objective')} s (bound {exact.get('bound')}); N × T1 = "
            f"{found.get('N_times_T1')}"
        )
    write_text_atomic(d / "README.md", "\n".join(summary) + "\n\n" + "\n".join(md))
    return found
