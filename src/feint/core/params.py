"""One parameters dataclass per method, in the manner of PyVRP's ``*Params``.

Each field carries its command-line flag and help text in its metadata, so ``feint plan``'s
options and their help are generated from these classes (:mod:`feint.cli`), and a documented
option cannot go missing. A params object checks its own values on construction and raises
:class:`~feint.core.errors.FeintError` naming the flag at fault.

This module imports no solver: the command line and the method table read it without pulling in
Pyomo, HiGHS or OR-Tools.
"""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any, Literal

from feint.core.errors import FeintError

Objective = Literal["time", "cost"]
Subtours = Literal["cuts", "flow", "none"]
Variant = Literal["band", "wave"]
Score = Literal["disclosure", "thesis"]
SpacingRule = Literal["delay", "reject"]
GameObserve = Literal["auto", "passes", "set"]
ProgressFn = Callable[[float], None]


def option(default: Any, help: str, *, choices: tuple[str, ...] | None = None) -> Any:
    """A params field with its ``feint plan`` flag (``--`` + the name with dashes) and help."""
    meta: dict[str, Any] = {"help": help}
    if choices is not None:
        meta["choices"] = choices
    return field(default=default, metadata=meta)


def check_q(q: float, field: str = "q") -> float:
    """A detection probability of Assumption 2 (thesis §3.2): in (0, 1]; else
    :class:`FeintError` naming ``field``."""
    if isinstance(q, bool) or not isinstance(q, (int, float)) or not 0.0 < q <= 1.0:
        raise FeintError(field, f"detection probability must be in (0, 1], got {q!r}")
    return float(q)


def usable_cores() -> int:
    """The CPU cores this process may use (its affinity, as ``taskset`` sets it): what
    ``workers=None`` means in every method and entry point."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # platforms without affinity
        return os.cpu_count() or 1


def flag_of(name: str) -> str:
    """The command-line flag of a params field: ``time_limit`` → ``--time-limit``."""
    return "--" + name.replace("_", "-")


def _seed() -> Any:
    return option(0, "Master seed; the same seed gives the same plan.")


def _time_limit() -> Any:
    return option(
        None,
        "Seconds for the whole run (randomized: T_c, the search; milp, cpsat: the routing 90 %, "
        "the spacing step the rest; recursive, exhaustive: the spacing step).",
    )


def _workers(what: str, default: str = "all") -> Any:
    return option(None, f"CPU cores the call may use ({what}; default: {default}).")


def _objective() -> Any:
    return option(
        "cost",
        "Problem 1 (time: min-max airborne time) or Problem 2 (cost: min-max cost), thesis §2.2.",
        choices=("time", "cost"),
    )


def _gap() -> Any:
    return option(1e-4, "Relative optimality gap at which the solver stops.")


WarmStart = Literal["routing", "randomized", "none"]
Formulation = Literal["auto", "undirected", "directed"]


def _warm_start() -> Any:
    return option(
        "routing",
        "The plan the solver starts from (MIP start or CP-SAT hints), kept when the solver "
        "ends with none or a worse one: routing (OR-Tools routing over the required "
        "elements), randomized (Algorithm 3.1) or none.",
        choices=("routing", "randomized", "none"),
    )


def _write_model(formats: str) -> Any:
    return option(None, f"Write the solver's model to FILE ({formats}).")


class Params:
    """Shared behaviour of the method parameter classes."""

    def _check_common(self) -> None:
        for f in dataclasses.fields(self):  # type: ignore[arg-type]
            allowed = f.metadata.get("choices")
            value = getattr(self, f.name)
            if allowed is not None and value not in allowed:
                raise FeintError(f.name, f"must be one of {', '.join(allowed)}, got {value!r}")
        time_limit = getattr(self, "time_limit", None)
        if time_limit is not None and not time_limit > 0:
            raise FeintError("time_limit", f"must be > 0, got {time_limit!r}")
        workers = getattr(self, "workers", None)
        if workers is not None and (isinstance(workers, bool) or workers < 1):
            raise FeintError("workers", f"must be >= 1, got {workers!r}")
        for name in ("node_limit", "work_limit"):
            limit = getattr(self, name, None)
            if limit is not None and (isinstance(limit, bool) or not limit > 0):
                raise FeintError(name, f"must be > 0, got {limit!r}")
        gap = getattr(self, "gap", None)
        if gap is not None and not 0 <= gap < 1:
            raise FeintError("gap", f"must be in [0, 1), got {gap!r}")

    def as_kwargs(self) -> dict[str, Any]:
        """The fields by name: the keyword arguments of the method's solve function."""
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}  # type: ignore[arg-type]

    @classmethod
    def names(cls) -> tuple[str, ...]:
        return tuple(f.name for f in dataclasses.fields(cls))  # type: ignore[arg-type]

    @classmethod
    def from_options(cls, method: str, options: Mapping[str, Any]) -> Any:
        """Build from keyword options; an option the method does not take is bad input."""
        known = set(cls.names())
        for name in options:
            if name not in known:
                users = [m for m, p in PARAMS.items() if name in p.names()]
                where = f"methods that take it: {', '.join(users)}" if users else "unknown option"
                raise FeintError(name, f"method {method!r} does not take it ({where})")
        return cls(**options)


@dataclass(frozen=True)
class RandomizedSearchParams(Params):
    """The randomized search (thesis §3.3): score, budget, seed and parallelism. Algorithm
    3.1's own parameters (P_r, P_d, p_n) are the scenario's ``randomized`` block."""

    seed: int = _seed()
    time_limit: float | None = _time_limit()
    iterations: int | None = option(
        None, "Candidates to draw (randomized); the plan is then the same on any --workers."
    )
    workers: int | None = _workers("randomized: one search thread each")
    score: Score = option(
        "disclosure",
        "Which generator the randomized method runs, named by what it minimises: disclosure "
        "(default) runs the annealer, which flies every route and scores eq. 3.1 over all of "
        "them; thesis runs Algorithm 3.1 scored by eq. 3.1 as the thesis wrote it, p_n as the "
        "scenario gives it.",
        choices=("disclosure", "thesis"),
    )
    spacing: SpacingRule = option(
        "delay",
        "How the generators keep ΔT: delay (default) gives a candidate that breaks it the "
        "launch delays of Model 2.3 (thesis §2.4); reject throws it away, as Algorithm 3.1's "
        "step 5 does (the factor study's rule).",
        choices=("delay", "reject"),
    )
    progress: ProgressFn | None = field(default=None, compare=False, metadata={"cli": False})

    def __post_init__(self) -> None:
        if self.score not in ("disclosure", "thesis"):
            raise FeintError("score", f"must be disclosure or thesis, got {self.score!r}")
        if self.iterations is not None and self.time_limit is not None:
            raise FeintError("iterations", "give a time limit or an iteration budget, not both")
        n = self.iterations
        if n is not None and (isinstance(n, bool) or n < 1):
            raise FeintError("iterations", f"must be >= 1, got {self.iterations!r}")
        self._check_common()


@dataclass(frozen=True)
class MilpParams(Params):
    """Models 2.2 + 2.3 with Pyomo and HiGHS (thesis §2.4)."""

    objective: Objective = _objective()
    time_limit: float | None = _time_limit()
    gap: float = _gap()
    subtours: Subtours = option(
        "cuts",
        "Subtour elimination: lazy cutsets, single-commodity flow, or none (Model 2.2, Fig 2-19).",
        choices=("cuts", "flow", "none"),
    )
    formulation: Formulation = option(
        "auto",
        "Model 2.2 over directed arcs with flow conservation (directed, the stronger LP on "
        "street graphs) or over undirected edges with per-agent multiplicities and parity "
        "(undirected: half the variables, faster for one agent on a complete graph); auto "
        "picks undirected for one agent when every pair of nodes is adjacent and subtours "
        "are cuts, directed otherwise.",
        choices=("auto", "undirected", "directed"),
    )
    warm_start: WarmStart = _warm_start()
    sum_bound: bool = option(
        False, "Bound the min-max by the aggregate problem min sum (up to half the time)."
    )
    write_model: str | None = _write_model("milp: .mps or .lp with its cuts; cpsat: .pb or .pbtxt")
    seed: int = _seed()
    workers: int | None = _workers("milp: HiGHS threads and the randomized warm start's threads")
    node_limit: int | None = option(
        None,
        "Branch-and-bound nodes of each MIP solve (HiGHS mip_max_nodes): a budget that ends at "
        "the same point on any machine.",
    )

    def __post_init__(self) -> None:
        self._check_common()


@dataclass(frozen=True)
class CpsatParams(Params):
    """Problems 1 and 2 with OR-Tools CP-SAT, then Model 2.3."""

    objective: Objective = _objective()
    time_limit: float | None = _time_limit()
    gap: float = _gap()
    warm_start: WarmStart = _warm_start()
    write_model: str | None = _write_model("milp: .mps or .lp with its cuts; cpsat: .pb or .pbtxt")
    seed: int = _seed()
    workers: int | None = _workers(
        "cpsat: CP-SAT's search workers, and the randomized warm start's threads",
        "one search worker, whose LP bounds the routing best",
    )
    work_limit: float | None = option(
        None,
        "CP-SAT's deterministic time (max_deterministic_time): a budget that ends at the same "
        "point on any machine.",
    )

    def __post_init__(self) -> None:
        self._check_common()


@dataclass(frozen=True)
class RecursiveParams(Params):
    """Algorithm 2.2 (band propagation) or 2.1 (wave propagation), thesis §2.3."""

    variant: Variant = option(
        "band",
        "Recursive method: Algorithm 2.2 (band) or 2.1 (wave).",
        choices=("band", "wave"),
    )
    band: int = option(
        0, "Recursive method, band: stages either side an agent may reach (Fig 2-10)."
    )
    objective: Objective = _objective()
    time_limit: float | None = _time_limit()

    def __post_init__(self) -> None:
        if isinstance(self.band, bool) or self.band < 0:
            raise FeintError("band", f"must be >= 0, got {self.band!r}")
        self._check_common()


@dataclass(frozen=True)
class ExhaustiveParams(Params):
    """Enumeration of every staged walk set of a tiny instance."""

    objective: Objective = _objective()
    time_limit: float | None = _time_limit()

    def __post_init__(self) -> None:
        self._check_common()


@dataclass(frozen=True)
class GameParams(Params):
    """A plan drawn from player one's equilibrium mixture of the exact game (thesis §3.2)."""

    q: float = option(
        1.0, "Game method: detection probability q of the game (Assumption 2), in (0, 1]."
    )
    observe: GameObserve = option(
        "auto",
        "Game method: the game's observations — passes with times (one agent), seen edge sets, "
        "or auto (passes where they can be enumerated).",
        choices=("auto", "passes", "set"),
    )
    seed: int = _seed()
    time_limit: float | None = _time_limit()

    def __post_init__(self) -> None:
        check_q(self.q, "q")
        self._check_common()


#: The params class of every method, by method name.
PARAMS: dict[str, type[Params]] = {
    "randomized": RandomizedSearchParams,
    "milp": MilpParams,
    "cpsat": CpsatParams,
    "recursive": RecursiveParams,
    "exhaustive": ExhaustiveParams,
    "game": GameParams,
}


def cli_fields() -> dict[str, tuple[dataclasses.Field[Any], tuple[str, ...]]]:
    """Every command-line field of every method, once: name → (its first field, the methods
    that take it), in the order they first appear."""
    out: dict[str, tuple[dataclasses.Field[Any], tuple[str, ...]]] = {}
    for method, cls in PARAMS.items():
        for f in dataclasses.fields(cls):  # type: ignore[arg-type]
            if f.metadata.get("cli", True) is False:
                continue
            first, users = out.get(f.name, (f, ()))
            out[f.name] = (first, (*users, method))
    return out


__all__ = [
    "PARAMS",
    "CpsatParams",
    "ExhaustiveParams",
    "MilpParams",
    "Objective",
    "Params",
    "RandomizedSearchParams",
    "RecursiveParams",
    "SpacingRule",
    "Subtours",
    "Variant",
    "cli_fields",
    "flag_of",
]
