"""What every method returns: one :class:`SolveResult`.

The shape follows Pyomo's ``contrib.solver`` results: *why* the method stopped
(:class:`Termination`) is kept apart from *what* it found (:class:`Status`), with the objective
and the bound side by side, and the method's own counters in a typed record (``stats``). A
plan's ``solver`` block is :meth:`SolveResult.solver`, the serialisation of the result, with the
keys of ``docs/formats.md`` §2.

Status and exit codes (``docs/formats.md`` §4):

* ``optimal`` / ``feasible`` — a feasible plan (exit 0); ``optimal`` only when the method proved
  it within its gap;
* ``not_found`` — the budget ran out without a feasible plan (exit 3);
* ``infeasible`` — the method proved there is none (exit 4).
"""

from __future__ import annotations

import dataclasses
import enum
from dataclasses import dataclass, field
from typing import Any, ClassVar, Generic

from typing_extensions import TypeVar

from feint.core.errors import EXIT_INFEASIBLE, EXIT_NOT_FOUND, EXIT_OK
from feint.core.plan import Plan
from feint.core.report import Report, markdown_table


class Status(enum.StrEnum):
    """What a method found."""

    OPTIMAL = "optimal"
    FEASIBLE = "feasible"
    NOT_FOUND = "not_found"
    INFEASIBLE = "infeasible"

    @property
    def has_plan(self) -> bool:
        return self in (Status.OPTIMAL, Status.FEASIBLE)

    @property
    def exit_code(self) -> int:
        if self.has_plan:
            return EXIT_OK
        return EXIT_INFEASIBLE if self is Status.INFEASIBLE else EXIT_NOT_FOUND


class Termination(enum.StrEnum):
    """Why a method stopped."""

    OPTIMAL = "optimal"  # proved within the gap
    INFEASIBLE = "infeasible"  # proved there is no solution
    TIME_LIMIT = "time_limit"
    ITERATIONS = "iterations"  # the randomized planner's candidate budget
    COMPLETED = "completed"  # a method without a budget ran to its end (recursion, enumeration)
    ITERATION_LIMIT = "iteration_limit"
    INTERRUPTED = "interrupted"
    UNBOUNDED = "unbounded"
    MODEL_INVALID = "model_invalid"
    ERROR = "error"
    UNKNOWN = "unknown"


class Stats:
    """Base of the per-method records: serialised field by field. A ``None`` field is left out
    unless it is declared with :func:`kept` (a key the plan file always has, null or not);
    fields marked ``metadata={"serialize": False}`` never go into the plan file.
    :data:`HEADLINE` names the counters a one-line summary shows (thesis §4.1's for the
    randomized search)."""

    #: the fields :meth:`SolveResult.summary_lines` shows, in order
    HEADLINE: ClassVar[tuple[str, ...]] = ()

    def headline(self) -> list[str]:
        """``name value`` of each :data:`HEADLINE` field."""
        return [f"{name} {getattr(self, name)}" for name in self.HEADLINE]

    def to_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {}
        for f in dataclasses.fields(self):  # type: ignore[arg-type]
            value = getattr(self, f.name)
            if f.metadata.get("serialize", True) is False:
                continue
            if value is None and not f.metadata.get("keep_none", False):
                continue
            out[f.metadata.get("key", f.name)] = (
                value.to_dict() if isinstance(value, Stats) else value
            )
        return out


def kept(default: Any = None) -> Any:
    """A stats field whose key the plan file always has, null when the value is None."""
    return field(default=default, metadata={"keep_none": True})


#: the type of a method's own record in :attr:`SolveResult.stats`
S = TypeVar("S", bound=Stats, default=Stats, covariant=True)


@dataclass(frozen=True)
class SolveResult(Report, Generic[S]):
    """A method's answer, generic in the type of the method's own record: ``feint.plan(sc,
    "milp")`` is typed ``SolveResult[MilpStats]``, so that ``out.stats.cuts_added`` type-checks.

    Attributes
    ----------
    method : str
        The method's name (``randomized``, ``milp``, …).
    status : Status
        What it found; ``plan`` is not None exactly when ``status.has_plan``.
    termination : Termination
        Why it stopped.
    plan : Plan or None
        The checked plan (through :func:`feint.planning.finish.finalize_plan`); its ``solver``
        block is :meth:`solver`.
    objective, bound, gap : float or None
        The plan's objective recomputed from the plan, the best proven bound, and the relative
        gap between them.
    wall_s : float
        Wall time of the whole solve, seconds.
    stats : Stats or None
        The method's own record (:class:`feint.planning.randomized.paths.RandomizedStats`,
        :class:`feint.planning.exact.milp.MilpStats`, …).
    message : str
        One line for the user when there is no plan.
    draft : Plan or None
        A plan that is not the answer but is kept for inspection: ``milp --subtours none``'s
        routes with their detached cycles (thesis Fig 2-19).
    """

    method: str
    status: Status
    termination: Termination
    plan: Plan | None = None
    objective: float | None = None
    bound: float | None = None
    gap: float | None = None
    wall_s: float = 0.0
    stats: S | None = None
    message: str = ""
    draft: Plan | None = field(default=None, repr=False)

    @property
    def exit_code(self) -> int:
        return self.status.exit_code

    @property
    def solver(self) -> dict[str, Any]:
        """The plan's ``solver`` block: termination, status, objective, bound, gap, wall time,
        then the method's own record."""
        head: dict[str, Any] = {
            "termination": str(self.termination),
            "status": str(self.status),
            "objective": self.objective,
            "bound": self.bound,
            "gap": self.gap,
            "wall_s": self.wall_s,
        }
        body = self.stats.to_dict() if self.stats is not None else {}
        return head | {k: v for k, v in body.items() if k not in head}

    def summary_lines(self) -> list[str]:
        """What ``feint plan`` tells on stderr: the status and why, the objective and bound,
        each agent's airborne time, the correlation, the method's headline counters, the wall
        time and the message."""
        bound = f", bound {self.bound:.6g}" if self.bound is not None else ""
        objective = f", objective {self.objective:.6g}{bound}" if self.objective is not None else ""
        lines = [f"status: {self.status} ({self.termination}){objective}"]
        if self.plan is not None:
            times = ", ".join(f"{a.name} {a.airborne:.1f} s" for a in self.plan.agents)
            lines.append(f"airborne: {times}")
            lines.append(f"correlation: {self.plan.metrics.get('correlation', float('nan')):.4f}")
        counts = self.stats.headline() if self.stats is not None else []
        lines.append(", ".join([*counts, f"wall_s {self.wall_s:.2f}"]))
        if self.message:
            lines.append(self.message)
        return lines

    def to_dict(self) -> dict[str, Any]:
        """The method's name, the plan's ``solver`` block and the message (the plan itself is
        :meth:`feint.core.plan.Plan.to_json`)."""
        return {"method": self.method, **self.solver, "message": self.message}

    def markdown_sections(self) -> list[tuple[str, str]]:
        rows = [(k, v) for k, v in self.to_dict().items() if v is not None and v != ""]
        return [("", markdown_table(["field", "value"], rows))]

    def with_plan(self, plan: Plan) -> SolveResult[S]:
        """This result with ``plan`` as its answer (when the status has a plan) or as its
        draft (otherwise), the plan's ``solver`` block set from the result as it stands: call
        it last, once the result is final."""
        planned = dataclasses.replace(plan, solver=self.solver)
        if self.status.has_plan:
            return dataclasses.replace(self, plan=planned, draft=None)
        return dataclasses.replace(self, plan=None, draft=planned)


__all__ = ["S", "SolveResult", "Stats", "Status", "Termination", "kept"]
