"""Thesis-style figures of scenarios and plans (matplotlib, no display needed).

* :func:`plot_environment` — Fig 3-11: reference route dark, deception routes light, areas of
  interest as squares, other streets faint, nodes as circles.
* :func:`plot_trajectories` — Fig 3-12: the agents' paths, one colour per agent, with direction
  arrows; optionally only what is flown in a time window.
* :func:`plot_observations` — Fig 3-13: what the observers record, (s along the route, t) per
  route, with each route's correlation in the legend.
* :func:`plot_subtours` — Fig 2-19: cycles detached from the routes, circled.
* :func:`plot_posteriors` — each static adversary's posterior over the routes at q = 1
  (:mod:`feint.evaluation.observers`, thesis §3.2): one group of bars per adversary, one bar per
  route.
* :func:`plot_plan` — the composite: trajectories and observations, whole mission and windows
  (and, with ``posteriors``, the adversaries' panel below).
* :func:`draw_plan` — what ``feint plot`` draws: the composite with the solver's subtours, or
  the planned legs against the flown track (:func:`plot_flight`).

Every ``plot_*`` takes an optional ``ax`` and returns it. They see only a scenario and a plan.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.patches import Ellipse

from feint.core.errors import FeintError
from feint.core.plan import Plan
from feint.core.scenario import Scenario
from feint.evaluation.metrics import correlations, observations
from feint.evaluation.observers import ambush_success, posteriors

AGENT_COLOURS = [plt.get_cmap("tab10")(k) for k in range(10)]
ROUTE_COLOURS = [plt.get_cmap("Dark2")(k) for k in range(8)]


def _xy(sc: Scenario, nodes: Sequence[str]) -> tuple[list[float], list[float]]:
    return [sc.nodes[n][0] for n in nodes], [sc.nodes[n][1] for n in nodes]


def plot_environment(scenario: Scenario, ax: Axes | None = None) -> Axes:
    """The environment graph as in thesis Fig 3-11."""
    ax = ax if ax is not None else plt.figure().add_subplot()
    for st in scenario.streets:
        xs, ys = _xy(scenario, st.nodes)
        ax.plot(xs, ys, color="0.75" if st.military else "0.88", lw=1.0, zorder=1)
    for k, route in enumerate(scenario.deception_routes):
        xs, ys = _xy(scenario, route)
        ax.plot(
            xs,
            ys,
            color="tab:cyan",
            lw=2.2,
            alpha=0.55,
            zorder=2,
            label="deception routes" if k == 0 else None,
        )
    if scenario.reference_route:
        xs, ys = _xy(scenario, scenario.reference_route)
        ax.plot(xs, ys, color="black", lw=2.8, zorder=3, label="reference route")
    pts = np.array(list(scenario.nodes.values()))
    ax.scatter(pts[:, 0], pts[:, 1], s=9, facecolors="white", edgecolors="0.45", lw=0.6, zorder=4)
    if scenario.areas_of_interest:
        xs, ys = _xy(scenario, [a.node for a in scenario.areas_of_interest])
        ax.scatter(
            xs,
            ys,
            marker="s",
            s=60,
            facecolors="none",
            edgecolors="tab:red",
            lw=1.5,
            zorder=5,
            label="areas of interest",
        )
    for end, mark in ((scenario.source, "^"), (scenario.target, "v")):
        x, y = scenario.nodes[end]
        ax.scatter([x], [y], marker=mark, s=70, color="tab:green", zorder=6)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("east (m)")
    ax.set_ylabel("north (m)")
    return ax


def _clip(p0: np.ndarray, p1: np.ndarray, t0: float, t1: float, lo: float, hi: float):  # type: ignore[no-untyped-def]
    """The part of a leg flown within [lo, hi], or None."""
    a, b = max(t0, lo), min(t1, hi)
    if b <= a:
        return None
    span = t1 - t0
    f0 = 0.0 if span <= 0 else (a - t0) / span
    f1 = 1.0 if span <= 0 else (b - t0) / span
    return p0 + f0 * (p1 - p0), p0 + f1 * (p1 - p0)


def plot_trajectories(
    scenario: Scenario,
    plan: Plan,
    ax: Axes | None = None,
    window: tuple[float, float] | None = None,
    environment: bool = True,
) -> Axes:
    """Each agent's path (Fig 3-12), arrows in the flight direction; with ``window`` only the
    legs flown within it."""
    ax = ax if ax is not None else plt.figure().add_subplot()
    if environment:
        plot_environment(scenario, ax)
    lo, hi = window if window is not None else (-np.inf, np.inf)
    for k, agent in enumerate(plan.agents):
        colour = AGENT_COLOURS[k % len(AGENT_COLOURS)]
        first = True
        for a, b in zip(agent.waypoints, agent.waypoints[1:]):
            p0, p1 = np.array([a.x, a.y]), np.array([b.x, b.y])
            part = _clip(p0, p1, a.depart, b.arrive, lo, hi)
            if part is None or np.allclose(part[0], part[1]):
                continue
            q0, q1 = part
            ax.plot(
                [q0[0], q1[0]],
                [q0[1], q1[1]],
                color=colour,
                lw=1.6,
                alpha=0.9,
                zorder=7,
                label=agent.name if first else None,
            )
            first = False
            mid = (q0 + q1) / 2
            d = (q1 - q0) * 0.01
            ax.annotate(
                "",
                xy=mid + d,
                xytext=mid - d,
                zorder=8,
                arrowprops={"arrowstyle": "-|>", "color": colour, "lw": 1.2},
            )
    if window is not None:
        ax.set_title(f"{window[0] / 60:.0f}–{window[1] / 60:.0f} min", fontsize=9)
    return ax


def plot_observations(
    scenario: Scenario,
    plan: Plan,
    ax: Axes | None = None,
    window: tuple[float, float] | None = None,
) -> Axes:
    """The observers' records (Fig 3-13): s along each route against time; the legend names
    each route with its correlation ρ_r over the whole mission."""
    ax = ax if ax is not None else plt.figure().add_subplot()
    obs = observations(scenario, plan)
    _, rho = correlations(scenario, plan)
    lo, hi = window if window is not None else (-np.inf, np.inf)
    for k, (name, rows) in enumerate(obs.items()):
        pts = [(t, s) for _, s, t in rows if lo <= t <= hi]
        r = rho.get(name)
        label = f"{name} (ρ = {r:+.2f})" if r is not None else f"{name} (ρ n/a)"
        colour = "black" if name == "reference" else ROUTE_COLOURS[k % len(ROUTE_COLOURS)]
        if pts:
            ts, ss = zip(*pts)
            ax.scatter(
                np.array(ts) / 60,
                ss,
                s=12,
                color=colour,
                label=label,
                marker="o" if name == "reference" else ".",
            )
        else:
            ax.scatter([], [], s=12, color=colour, label=label)
    ax.set_xlabel("time (min)")
    ax.set_ylabel("s along route (m)")
    return ax


def plot_subtours(
    scenario: Scenario, cycles: Sequence[Sequence[str]], ax: Axes | None = None
) -> Axes:
    """Circle cycles detached from the agents' routes (thesis Fig 2-19)."""
    ax = ax if ax is not None else plt.figure().add_subplot()
    for k, cyc in enumerate(cycles):
        xs, ys = _xy(scenario, [*cyc, cyc[0]])
        ax.plot(
            xs, ys, color="tab:red", lw=1.8, ls="--", zorder=9, label="subtours" if k == 0 else None
        )
        cx, cy = float(np.mean(xs)), float(np.mean(ys))
        w = max(xs) - min(xs) + 120
        h = max(ys) - min(ys) + 120
        ax.add_patch(Ellipse((cx, cy), w, h, fill=False, color="tab:red", lw=1.2, zorder=9))
    return ax


def plot_posteriors(scenario: Scenario, plan: Plan, ax: Axes | None = None) -> Axes:
    """Each static adversary's posterior over the routes at q = 1 (thesis §3.2): a group of
    bars per adversary, one bar per route (the reference black, named in the legend), and each
    adversary's ambush success under its name on the x axis; the dotted line is chance."""
    ax = ax if ax is not None else plt.figure().add_subplot()
    post = posteriors(scenario, plan)
    names = [n for n, _ in scenario.routes()]
    width = 0.8 / max(len(names), 1)
    for k, route in enumerate(names):
        colour = "black" if route == "reference" else ROUTE_COLOURS[k % len(ROUTE_COLOURS)]
        xs = np.arange(len(post)) + (k - (len(names) - 1) / 2) * width
        ax.bar(xs, [p[route] for p in post.values()], width, color=colour, label=route)
    ax.set_xticks(
        np.arange(len(post)),
        [f"{a}\nsuccess {ambush_success(np.array(list(p.values()))):.2f}" for a, p in post.items()],
        fontsize=8,
    )
    ax.set_ylim(0, 1.05)
    ax.set_ylabel("P(route is the reference)")
    if names:
        ax.axhline(1 / len(names), color="0.5", lw=0.8, ls=":")
        ax.legend(fontsize=7, loc="best")
    return ax


def plot_plan(
    scenario: Scenario,
    plan: Plan,
    windows: int = 3,
    cycles: Sequence[Sequence[str]] | None = None,
    posteriors: bool = False,
) -> Figure:
    """Trajectories (top row) and observations (bottom row): the whole mission, then
    ``windows`` consecutive time windows (default thirds), as thesis Figs 3-12 and 3-13. With
    ``posteriors``, a third row holds :func:`plot_posteriors` (the static adversaries' posterior
    per route at q = 1) across the figure.

    Raises
    ------
    FeintError
        ``windows`` below 1.
    """
    if isinstance(windows, bool) or not isinstance(windows, int) or windows < 1:
        raise FeintError("windows", f"must be an integer >= 1, got {windows!r}")
    end = max((a.waypoints[-1].arrive for a in plan.agents if a.waypoints), default=1.0)
    edges = np.linspace(0.0, end, windows + 1)
    cols = 1 + windows
    if posteriors:
        fig = plt.figure(figsize=(4.2 * cols, 11.0))
        grid = fig.add_gridspec(3, cols, height_ratios=(1.0, 1.0, 0.8))
        axes = np.array([[fig.add_subplot(grid[r, c]) for c in range(cols)] for r in range(2)])
        plot_posteriors(scenario, plan, fig.add_subplot(grid[2, :]))
        fig.axes[-1].set_title("adversaries' posterior per route (q = 1)", fontsize=10)
    else:
        fig, axes = plt.subplots(2, cols, figsize=(4.2 * cols, 7.6), squeeze=False)
    plot_trajectories(scenario, plan, axes[0, 0])
    if cycles:
        plot_subtours(scenario, cycles, axes[0, 0])
    axes[0, 0].set_title(f"(a) {scenario.name}: {plan.method}", fontsize=10)
    axes[0, 0].legend(fontsize=7, loc="best")
    plot_observations(scenario, plan, axes[1, 0])
    axes[1, 0].set_title("observations, whole mission", fontsize=10)
    if scenario.routes():
        axes[1, 0].legend(fontsize=6, loc="best")
    for w in range(windows):
        win = (float(edges[w]), float(edges[w + 1]))
        plot_trajectories(scenario, plan, axes[0, w + 1], window=win)
        plot_observations(scenario, plan, axes[1, w + 1], window=win)
        axes[0, w + 1].set_title(
            f"({chr(98 + w)}) {win[0] / 60:.0f}–{win[1] / 60:.0f} min", fontsize=10
        )
        axes[1, w + 1].set_title(
            f"observations {win[0] / 60:.0f}–{win[1] / 60:.0f} min", fontsize=10
        )
    corr = plan.metrics.get("correlation")
    fig.suptitle(
        f"{scenario.name} — {plan.method}"
        + (f", correlation {corr:.3f}" if isinstance(corr, float) else ""),
        fontsize=12,
    )
    fig.tight_layout()
    return fig


def plot_flight(scenario: Scenario, plan: Plan, report: Any) -> Figure:
    """The flight check of thesis §4.2 (:func:`feint.evaluation.fly.fly_plan`'s ``report``): each
    agent's planned legs (dashed) against its flown track (solid) on the environment, titled with
    whether the flown timing holds."""
    fig = plt.figure(figsize=(8, 6))
    ax = fig.add_subplot()
    plot_environment(scenario, ax)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for k, (p, f) in enumerate(zip(plan.agents, report.agents, strict=True)):
        c = colors[k % len(colors)]
        ax.plot(
            [w.x for w in p.waypoints],
            [w.y for w in p.waypoints],
            ls="--",
            color=c,
            lw=1.0,
            zorder=4,
            label=f"{p.name} planned",
        )
        if len(f.track):
            ax.plot(
                f.track[:, 1], f.track[:, 2], color=c, lw=1.6, zorder=5, label=f"{p.name} flown"
            )
    if report.holds:
        verdict = "the flown plan holds"
    else:
        kinds = sorted({v.split(":", 1)[0] for v in report.violations})
        verdict = f"{len(report.violations)} broken on the flown timing ({', '.join(kinds)})"
    ax.set_title(f"{scenario.name}: planned against flown — {verdict}", fontsize=9)
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend(fontsize=7, loc="best")
    return fig


def draw_plan(
    scenario: Scenario,
    plan: Plan,
    *,
    windows: int = 3,
    posteriors: bool = True,
    flown: bool = False,
) -> Figure:
    """The figure ``feint plot`` draws: :func:`plot_plan` with the subtours the solver found
    circled (Fig 2-19), or with ``flown`` :func:`plot_flight` of the flight check with the
    scenario's vehicle (thesis §4.2). A plan of another scenario is refused
    (:func:`~feint.evaluation.check.require_plan_of`)."""
    from feint.evaluation.check import require_plan_of

    require_plan_of(scenario, plan)
    if flown:
        from feint.evaluation.fly import fly_plan, vehicle_for

        return plot_flight(scenario, plan, fly_plan(scenario, plan, vehicle_for(scenario)))
    cycles = [c for per in plan.solver.get("subtours_found", []) for c in per]
    return plot_plan(scenario, plan, windows=windows, cycles=cycles or None, posteriors=posteriors)


def legend_labels(ax: Axes) -> list[str]:
    """The labels an axes' legend shows (for tests and reports)."""
    leg = ax.get_legend()
    return [] if leg is None else [t.get_text() for t in leg.get_texts()]


__all__: list[Any] = [
    "draw_plan",
    "legend_labels",
    "plot_environment",
    "plot_flight",
    "plot_observations",
    "plot_plan",
    "plot_posteriors",
    "plot_subtours",
    "plot_trajectories",
]
