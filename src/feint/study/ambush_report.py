"""The report of the ambush game over many plans (:func:`feint.study.ambush.evaluate`), and its
renderings: Markdown (a summary, then one row per adversary), CSV (one row per adversary with
the header fields repeated) and JSON (docs/formats.md §5)."""

from __future__ import annotations

import csv
import dataclasses
import io
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from feint.core.report import Report
from feint.evaluation.compare import markdown_cell
from feint.planning.game.report import GameSummary

#: The columns of the table of adversaries, in order.
COLUMNS = [
    "adversary",
    "success",
    "low",
    "high",
    "balanced",
    "chance",
    "ratio",
    "high_ratio",
    "entropy_bits",
    "max_entropy_bits",
]
#: The header fields repeated on every CSV row.
HEADER = [
    "scenario",
    "method",
    "plans",
    "found",
    "feasible_share",
    "valid_share",
    "q",
    "deterministic",
]


@dataclass(frozen=True)
class AdversaryScore(Report):
    """One adversary against the test plans (docs/formats.md §5).

    ``success`` is the mean ambush success over the test plans found, ``low``/``high`` its 95 %
    Wilson interval, ``balanced`` the success averaged over the hypotheses on the training
    plans; ``chance`` = 1/|R|, ``ratio`` = success/chance, ``high_ratio`` = high/chance; and the
    mean entropy of the posterior against log2 |R|. NaN where no plan was found."""

    adversary: str
    success: float
    low: float
    high: float
    balanced: float
    chance: float
    ratio: float
    high_ratio: float
    entropy_bits: float
    max_entropy_bits: float


@dataclass(frozen=True)
class EvaluationCost(Report):
    """What the evaluation cost: the plans' wall seconds (summed over the stored plans), the
    fitting of the trained adversaries, and this run's plans made, skipped and elapsed time."""

    test_wall_s: float
    train_wall_s: float
    fit_wall_s: float
    plans_made: int
    ran: int = 0
    skipped: int = 0
    elapsed_s: float = 0.0


@dataclass(frozen=True)
class GameSkipped(Report):
    """The game was not solved beside the report, and why."""

    skipped: str


def game_line(game: GameSummary | GameSkipped) -> str:
    """The report's summary line of the game beside it."""
    if isinstance(game, GameSkipped):
        return f"- game value: not computed ({game.skipped})"
    seen = "passes with times" if game.observe == "passes" else "seen edge sets"
    return (
        f"- game value (thesis §3.2, exact): {_cell(game.value)} at q = {_cell(game.q)} on "
        f"{seen} — the least any planner discloses to a player two who knows its mixture; "
        f"compare the `balanced` column ({game.strategies} pure strategies of player one; "
        "`feint game`)"
    )


@dataclass(frozen=True)
class EvaluationReport(Report):
    """How much a method's plans disclose (thesis §3.2): the evaluation's set-up, the plans
    found, each adversary's success and the game's value beside (docs/formats.md §5)."""

    scenario: str
    method: str
    options: Mapping[str, Any]
    time_limit: float | None
    plans: int
    found: int
    train: int
    training_found: int
    training_found_by_hypothesis: tuple[int, ...]
    routes: int
    q: float
    seed: int
    feasible_share: float
    valid_share: float
    training_valid_share: float
    deterministic: bool
    strategy: str
    cost: EvaluationCost
    adversaries: tuple[AdversaryScore, ...]
    game: GameSummary | GameSkipped

    def score_of(self, adversary: str) -> AdversaryScore:
        """The row of one adversary (``"learned"``, ``"coverage"``, ...)."""
        for row in self.adversaries:
            if row.adversary == adversary:
                return row
        raise KeyError(adversary)

    def summary_lines(self) -> list[str]:
        """The Markdown heading and the summary list above the table of adversaries."""
        c = self.cost
        options = "".join(f" --{k.replace('_', '-')} {v}" for k, v in self.options.items())
        each = f", {self.time_limit:g} s each" if self.time_limit else ""
        pure = (
            " — a deterministic method plays a pure strategy: an adversary who knows the "
            "method knows the plan"
        )
        return [
            f"# {self.scenario}: {self.method}{options}, {self.plans} test plans{each}",
            "",
            f"- found: {self.found} of {self.plans}, feasible share "
            f"{_cell(self.feasible_share)}, valid share {_cell(self.valid_share)}",
            f"- training plans: {self.training_found} of {self.train * self.routes} "
            f"({self.train} per hypothesis, {self.routes} routes; found per hypothesis "
            f"{list(self.training_found_by_hypothesis)})",
            f"- detection probability q = {_cell(self.q)}, seed {self.seed}",
            f"- strategy: {self.strategy}" + (pure if self.deterministic else ""),
            f"- cost: test plans {c.test_wall_s:.1f} s, training plans {c.train_wall_s:.1f} s, "
            f"fitting {c.fit_wall_s:.2f} s, {c.plans_made} plans",
            game_line(self.game),
        ]

    def markdown_sections(self) -> list[tuple[str, str]]:
        """The summary, then one table row per adversary."""
        table = [
            "| " + " | ".join(COLUMNS) + " |",
            "|" + "---|" * len(COLUMNS),
            *(
                "| " + " | ".join(_cell(v) for v in _values(r).values()) + " |"
                for r in self.adversaries
            ),
        ]
        return [("", "\n".join(self.summary_lines())), ("", "\n".join(table))]

    def to_csv(self) -> str:
        """One CSV row per adversary, with the report's header fields repeated."""
        buf = io.StringIO()
        w = csv.DictWriter(buf, fieldnames=[*HEADER, "game_value", *COLUMNS])
        w.writeheader()
        head = {k: getattr(self, k) for k in HEADER}
        value = self.game.value if isinstance(self.game, GameSummary) else None
        for r in self.adversaries:
            w.writerow({**head, "game_value": value, **_values(r)})
        return buf.getvalue()


def _cell(v: Any) -> str:
    return markdown_cell(v, false="no")


def _values(row: AdversaryScore) -> dict[str, Any]:
    """A row's fields as they are (NaN stays NaN), in :data:`COLUMNS` order."""
    return {f.name: getattr(row, f.name) for f in dataclasses.fields(row)}


__all__ = [
    "COLUMNS",
    "HEADER",
    "AdversaryScore",
    "EvaluationCost",
    "EvaluationReport",
    "GameSkipped",
    "game_line",
]
