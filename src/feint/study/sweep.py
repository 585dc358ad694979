"""Batch experiments: the factor study of thesis §4.1 as resumable sweeps, on local cores or a
Dask cluster.

A sweep spec (YAML, ``format: feint-sweep/1``) names a scenario, a grid of factors,
repetitions and a master seed. Every execution — one point of the grid and one repetition —
has its own seed derived from (master seed, execution index), so it is reproducible on its own
and shares nothing with any other. T_c may run as ``T_c × rate`` iterations (``budget:
iterations``, the rate defaulting to the thesis's 66,581 candidates/s, so that results do not
depend on the machine) or as wall-clock seconds (``budget: wall``).

Results are a Parquet dataset: one file per finished batch, written to a temporary name and
renamed, so an interrupted sweep (SIGINT or SIGKILL) loses only the batches in flight and leaves
no half-written file; resuming (``resume``, ``feint sweep --resume``) skips every execution
already stored.

Factors: ``deception_probability`` (p_n), ``endurance`` (T_max, s), ``spacing`` (ΔT, s),
``loiter`` (t_v of every area of interest, s), ``budget_seconds`` (T_c), ``budget_iterations``,
``agents`` (N), ``speed`` (m/s), ``reference_cost`` (a_r), ``deception_cost`` (a_d).

Note on the thesis's count: Table 4.1's grid is 6 × 9 × 5 × 5 × 5 = 6,750 points, × 10
repetitions = 67,500 executions. The thesis prints 249,750 and "just over 69 hours": 249,750 is
the total T_c in seconds (10 × 1,350 × (0.5 + 1 + 2 + 5 + 10)), i.e. 69.4 hours.
"""

from __future__ import annotations

import functools
import hashlib
import itertools
import json
import logging
import math
import signal
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, Literal

import numpy as np
from pydantic import ValidationError

from feint.core import clock
from feint.core._io import StrictModel, load_yaml, read_text, schema_error, write_atomic
from feint.core.errors import FeintError
from feint.core.params import usable_cores
from feint.core.report import Report
from feint.core.scenario import Scenario, load_scenario, scenario_from_dict, scenario_to_dict

log = logging.getLogger(__name__)

FORMAT = "feint-sweep/1"
THESIS_RATE = 66_581.0
FACTORS = (
    "deception_probability",
    "endurance",
    "spacing",
    "loiter",
    "budget_seconds",
    "budget_iterations",
    "agents",
    "speed",
    "reference_cost",
    "deception_cost",
)
COUNTERS = ("candidates", "met_endurance", "met_spacing", "first_feasible", "improvements")


@dataclass(frozen=True)
class SweepSpec:
    name: str
    scenario: str
    factors: tuple[tuple[str, tuple[float, ...]], ...]
    repetitions: int = 1
    seed: int = 0
    rate: float = THESIS_RATE
    budget: str = "iterations"
    batch: int = 25

    @property
    def points(self) -> int:
        return math.prod(len(v) for _, v in self.factors)

    @property
    def total(self) -> int:
        return self.points * self.repetitions

    def heading(self) -> str:
        """One line naming the study: its name, executions and scenario."""
        return f"{self.name}: {self.total:,} executions on {self.scenario}"


class _RawSweep(StrictModel):
    format: Literal["feint-sweep/1"]
    name: str
    description: str | None = None
    scenario: str
    factors: Any
    repetitions: int = 1
    seed: int = 0
    rate: float = THESIS_RATE
    budget: Literal["iterations", "wall"] = "iterations"
    batch: int = 25


def _factor_grid(factors: Any) -> tuple[tuple[str, tuple[float, ...]], ...]:
    """The grid's factors in file order, each with its values."""
    if not isinstance(factors, dict) or not factors:
        raise FeintError("factors", "expected a non-empty mapping of factor -> values")
    grid = []
    for name, values in factors.items():
        if name not in FACTORS:
            raise FeintError(f"factors.{name}", f"unknown factor (known: {', '.join(FACTORS)})")
        if not isinstance(values, list) or not values:
            raise FeintError(f"factors.{name}", "expected a non-empty list of values")
        for k, v in enumerate(values):
            if isinstance(v, bool) or not isinstance(v, (int, float)):
                raise FeintError(f"factors.{name}[{k}]", f"expected a number, got {v!r}")
        grid.append((str(name), tuple(float(v) for v in values)))
    return tuple(grid)


def _check_factor_values(spec: SweepSpec) -> None:
    """Each value through the scenario's own rules (endurance > 0, p_n in [0, 1], a budget of
    at least one iteration, ...), before any execution runs with it."""
    base = base_scenario(spec.scenario)  # fails early on a bad scenario (and parses it once)
    for name, values in spec.factors:
        for k, v in enumerate(values):
            try:
                scenario_from_dict(scenario_to_dict(apply_factors(base, {name: v})))
            except FeintError as exc:
                raise FeintError(f"factors.{name}[{k}]", f"{v:g} is not allowed: {exc}") from None


def load_sweep(path: str | Path) -> SweepSpec:
    """Read and validate a sweep spec; errors name the field (exit 2)."""
    data = load_yaml(read_text(path, where="sweep"), where="sweep")
    if not isinstance(data, dict):
        raise FeintError("sweep", "expected a mapping at the top level")
    try:
        raw = _RawSweep.model_validate(data)
    except ValidationError as exc:
        raise schema_error(exc, expected=FORMAT) from None
    for key, count in (("repetitions", raw.repetitions), ("batch", raw.batch)):
        if count < 1:
            raise FeintError(key, f"must be an integer >= 1, got {count!r}")
    if raw.rate <= 0:
        raise FeintError("rate", f"must be > 0, got {raw.rate!r}")
    spec = SweepSpec(
        raw.name,
        raw.scenario,
        _factor_grid(raw.factors),
        raw.repetitions,
        raw.seed,
        float(raw.rate),
        raw.budget,
        raw.batch,
    )
    _check_factor_values(spec)
    return spec


@dataclass(frozen=True)
class Execution:
    index: int
    repetition: int
    factors: dict[str, float]


def executions(spec: SweepSpec) -> Iterator[Execution]:
    """Every execution of the grid, in a fixed order (grid points, then repetitions)."""
    names = [n for n, _ in spec.factors]
    index = 0
    for values in itertools.product(*[v for _, v in spec.factors]):
        for rep in range(spec.repetitions):
            yield Execution(index, rep, dict(zip(names, values, strict=True)))
            index += 1


def execution_seed(spec: SweepSpec, index: int) -> int:
    """The seed of one execution: a function of the master seed and its index only."""
    ss = np.random.SeedSequence(entropy=spec.seed, spawn_key=(index,))
    return int(ss.generate_state(1, np.uint64)[0] >> np.uint64(1))


def apply_factors(sc: Scenario, factors: dict[str, float]) -> Scenario:
    """The scenario with an execution's factor values."""
    rz = sc.randomized
    for name, v in factors.items():
        if name == "deception_probability":
            rz = replace(rz, deception_probability=v)
        elif name == "budget_seconds":
            rz = replace(rz, budget_seconds=v, budget_iterations=None)
        elif name == "budget_iterations":
            rz = replace(rz, budget_iterations=int(v), budget_seconds=None)
        elif name == "endurance":
            sc = replace(sc, agents=tuple(replace(a, endurance=v) for a in sc.agents))
        elif name == "speed":
            sc = replace(sc, agents=tuple(replace(a, speed=v) for a in sc.agents))
        elif name == "agents":
            sc = sc.with_agent_count(int(v))
        elif name == "spacing":
            sc = replace(sc, spacing=v)
        elif name == "loiter":
            sc = replace(
                sc, areas_of_interest=tuple(replace(a, loiter=v) for a in sc.areas_of_interest)
            )
        elif name == "reference_cost":
            sc = replace(sc, cost_reference=v)
        elif name == "deception_cost":
            sc = replace(sc, cost_deception=v)
    return replace(sc, randomized=rz)


@functools.lru_cache(maxsize=8)
def _parsed_scenario(ref: str, stamp: int) -> Scenario:
    return load_scenario(ref).with_point_masses()


def base_scenario(ref: str) -> Scenario:
    """The sweep's scenario, parsed once per process (and again if its file changes), not
    once per batch: with batches of short executions, parsing the YAML for every batch would
    cost more than the work outside the timed solves.

    Its agents are point masses (:meth:`~feint.core.scenario.Scenario.with_point_masses`):
    the sweep is thesis §4.1's experiment on Algorithm 3.1 as written, which times straight
    legs and rejects a candidate that breaks ΔT (``spacing="reject"``), so a vehicle block in
    the scenario does not move its tables."""
    path = Path(ref)
    return _parsed_scenario(ref, path.stat().st_mtime_ns if path.is_file() else 0)


def run_batch(spec: SweepSpec, batch: Sequence[Execution]) -> list[dict[str, Any]]:
    """Run executions one after the other on one core; a top-level function, so that process
    pools and Dask workers can run it. Consecutive executions of one grid point (its
    repetitions) share the scenario and its graph."""
    from feint.core.graph import build_graph
    from feint.planning.randomized.paths import RandomizedStats, solve_randomized

    base = base_scenario(spec.scenario)
    rows = []
    last: dict[str, float] | None = None
    for ex in batch:
        if ex.factors != last:
            sc = apply_factors(base, ex.factors)
            graph = build_graph(sc)
            last = ex.factors
        rz = sc.randomized
        t_c = rz.budget_seconds
        if rz.budget_iterations is not None:
            kw: dict[str, Any] = {"iterations": rz.budget_iterations}
        elif spec.budget == "iterations":
            kw = {"iterations": max(1, round((t_c or 10.0) * spec.rate))}
        else:
            kw = {"time_limit": t_c or 10.0}
        seed = execution_seed(spec, ex.index)
        t0 = clock.now()
        res = solve_randomized(sc, seed=seed, workers=1, spacing="reject", graph=graph, **kw)
        wall = clock.now() - t0
        assert isinstance(res.stats, RandomizedStats)
        c = res.stats.counters
        rows.append(
            {
                "index": ex.index,
                "repetition": ex.repetition,
                **ex.factors,
                "seed": seed,
                **{k: int(c[k]) for k in COUNTERS},
                "correlation": float(c["correlation"]),
                "converged": int(c["met_spacing"] > 0),
                "wall_s": wall,
            }
        )
    return rows


def provenance(spec: SweepSpec) -> dict[str, Any]:
    """What a results row depends on besides its own index: the random stream of the planner
    (:data:`feint.planning.randomized.paths.STREAM`) and the spec's grid, repetitions, seed and
    budget (not its batch size). Stored with every part, so that ``--resume`` never mixes rows
    of another stream or another grid under the same indices."""
    from feint.planning.randomized.paths import STREAM

    key = {
        "scenario": spec.scenario,
        "factors": [[n, list(v)] for n, v in spec.factors],
        "repetitions": spec.repetitions,
        "seed": spec.seed,
        "rate": spec.rate,
        "budget": spec.budget,
    }
    digest = hashlib.sha256(json.dumps(key, sort_keys=True).encode()).hexdigest()[:16]
    return {"stream": STREAM, "spec": digest}


class ResultStore:
    """A Parquet dataset of finished executions: ``part-<first index>.parquet`` files, each
    carrying the :func:`provenance` of its rows in the Parquet metadata (key ``feint``)."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)

    def provenances(self) -> dict[Path, dict[str, Any] | None]:
        """Each part's provenance; None for parts written before provenance was stored."""
        import pyarrow.parquet as pq

        out: dict[Path, dict[str, Any] | None] = {}
        for part in self.parts():
            meta = pq.read_schema(part).metadata or {}
            raw = meta.get(b"feint")
            out[part] = json.loads(raw) if raw else None
        return out

    def parts(self) -> list[Path]:
        return sorted(self.path.glob("part-*.parquet"))

    def finished(self) -> set[int]:
        import pyarrow.parquet as pq

        done: set[int] = set()
        for part in self.parts():
            done.update(int(i) for i in pq.read_table(part, columns=["index"])["index"].to_pylist())
        return done

    def write(self, rows: list[dict[str, Any]], origin: dict[str, Any] | None = None) -> Path:
        import pyarrow as pa
        import pyarrow.parquet as pq

        self.path.mkdir(parents=True, exist_ok=True)
        first = min(r["index"] for r in rows)
        final = self.path / f"part-{first:09d}.parquet"
        table = pa.Table.from_pylist(rows)
        if origin is not None:
            table = table.replace_schema_metadata({b"feint": json.dumps(origin).encode()})
        # temporary name .part-*.tmp: a run killed while writing leaves that, which the next
        # run deletes
        write_atomic(final, lambda tmp: pq.write_table(table, tmp), suffix=".tmp")
        return final

    def read(self) -> Any:
        import pandas as pd

        parts = self.parts()
        if not parts:
            raise FeintError("results", f"no results in {str(self.path)!r}")
        df = pd.concat([pd.read_parquet(p) for p in parts], ignore_index=True)
        return df.sort_values("index").reset_index(drop=True)


def _stop_now(pool: ProcessPoolExecutor) -> None:
    """Drop the queued batches and end the running ones at once. The executor has no public
    way to end running work (``shutdown`` waits for it), so its worker processes, held in
    CPython's ``_processes``, are terminated."""
    procs = list((getattr(pool, "_processes", None) or {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    for proc in procs:
        proc.terminate()
    for proc in procs:
        proc.join(timeout=10)


def _ignore_interrupts() -> None:
    """Pool workers leave SIGINT to the parent, which stops them all at once (a worker that
    took it would drop its batch and then take the next one)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def open_store(
    out: str | Path,
    origin: dict[str, Any],
    *,
    resume: bool,
    option: str = "out",
) -> tuple[ResultStore, set[int]]:
    """The results folder of a resumable run and the indices it already holds.

    Without ``resume`` the folder must hold no part (else :class:`FeintError` naming the
    parameter ``option``, the folder's); with it, every part must carry ``origin`` as its
    provenance (else :class:`FeintError` naming ``resume``). Temporary files of a part in
    flight when a previous run was killed are deleted."""
    store = ResultStore(out)
    if store.parts() and not resume:
        raise FeintError(
            option, f"{str(store.path)!r} already holds results; resume it or give another folder"
        )
    for tmp in store.path.glob(".part-*.tmp") if store.path.exists() else []:
        tmp.unlink()  # a batch that was in flight when a previous run was killed
    if resume:
        for part, found in store.provenances().items():
            if found != origin:
                raise FeintError(
                    "resume",
                    f"{part.name} in {str(store.path)!r} was written "
                    + (
                        f"by stream {found.get('stream')} for spec {found.get('spec')}"
                        if found
                        else "without provenance (an older feint)"
                    )
                    + f"; this run is stream {origin['stream']} for spec {origin['spec']}: "
                    "its rows would not match, so write to a new directory",
                )
    done = store.finished() if resume else set()
    return store, done


def run_batches(
    fn: Callable[[Any], list[dict[str, Any]]],
    batches: Sequence[Any],
    store: ResultStore,
    origin: dict[str, Any] | None,
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    progress: Callable[[int, int], None] | None = None,
    finished: int = 0,
    total: int = 0,
    in_process: bool = False,
) -> None:
    """Run ``fn`` on every batch and store each batch's rows as one part as soon as it is done.

    ``fn`` must be a top-level function (or a :func:`functools.partial` of one), so that process
    pools and Dask workers can run it. ``scheduler`` (``tcp://host:port``) runs the batches on a
    Dask distributed cluster; else a local process pool of ``workers`` (default: all cores), or
    this process with ``in_process``. ``progress(done, total)`` is called before the first batch
    and after each, starting from ``finished``. An interrupt or a failed batch stops the workers
    at once: the parts already stored stay, only the batches in flight are lost."""
    if progress:
        progress(finished, total)
    if scheduler:
        from distributed import Client
        from distributed import as_completed as dask_completed

        with Client(scheduler, timeout="20s") as client:  # type: ignore[no-untyped-call]
            futures = [client.submit(fn, b, pure=False) for b in batches]
            for fut in dask_completed(futures):  # type: ignore[no-untyped-call]
                rows = fut.result()
                store.write(rows, origin)
                finished += len(rows)
                if progress:
                    progress(finished, total)
    elif in_process:
        for b in batches:
            rows = fn(b)
            store.write(rows, origin)
            finished += len(rows)
            if progress:
                progress(finished, total)
    else:
        n = workers or usable_cores()
        # (a process pool that notices a worker killed from outside — the OOM killer — and
        # fails with BrokenProcessPool, where multiprocessing.Pool would wait forever)
        pool = ProcessPoolExecutor(max_workers=n, initializer=_ignore_interrupts)
        try:
            futs = [pool.submit(fn, b) for b in batches]
            for f in as_completed(futs):
                rows = f.result()
                store.write(rows, origin)
                finished += len(rows)
                if progress:
                    progress(finished, total)
        except BaseException:
            # an interrupt (SIGINT to the run or, as with Ctrl-C, to its whole process group)
            # or a failed batch: stop the workers now. The rows already stored stay; only the
            # batches in flight are lost, and --resume runs them again.
            _stop_now(pool)
            raise
        pool.shutdown()


@dataclass(frozen=True)
class SweepReport(Report):
    """What one run of a sweep did: the study's executions, those this run ran and those it
    skipped as already stored, its wall time and the results folder."""

    name: str
    scenario: str
    executions: int
    ran: int
    skipped: int
    wall_s: float
    out: str

    def summary_lines(self) -> list[str]:
        """The run in one line, for the command line."""
        return [f"  ran {self.ran:,}, skipped {self.skipped:,} already done, {self.wall_s:.1f} s"]


def run_sweep(
    spec: SweepSpec,
    out: str | Path,
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    resume: bool = False,
    progress: Callable[[int, int], None] | None = None,
) -> SweepReport:
    """Run (or resume) a sweep.

    Parameters
    ----------
    spec : SweepSpec
        The study (:func:`load_sweep`).
    out : path
        The results folder (a Parquet dataset); it must hold no results unless ``resume``.
    workers : int or None
        The CPU cores the sweep may use, one process per core (None: all cores).
    scheduler : str or None
        A Dask distributed scheduler ``tcp://host:port`` that runs the batches instead.
    resume : bool
        Skip the executions already stored in ``out`` (of the same spec and random stream).
    progress : callable or None
        ``progress(done, total)`` before the first batch and after each.

    Returns
    -------
    SweepReport
        The counts and the wall time of this run.

    Raises
    ------
    FeintError
        Bad input, naming the parameter (``workers``, ``out``, ``resume``).
    """
    if workers is not None and (
        isinstance(workers, bool) or not isinstance(workers, int) or workers < 1
    ):
        raise FeintError("workers", f"must be an integer >= 1, got {workers!r}")
    if workers is not None and scheduler is not None:
        raise FeintError("workers", "give workers or a scheduler, not both")
    origin = provenance(spec)
    store, done = open_store(out, origin, resume=resume)
    todo = [ex for ex in executions(spec) if ex.index not in done]
    batches = [todo[i : i + spec.batch] for i in range(0, len(todo), spec.batch)]
    t0 = clock.now()
    run_batches(
        functools.partial(run_batch, spec),
        batches,
        store,
        origin,
        workers=workers,
        scheduler=scheduler,
        progress=progress,
        finished=len(done),
        total=spec.total,
    )
    return SweepReport(
        name=spec.name,
        scenario=spec.scenario,
        executions=spec.total,
        ran=len(todo),
        skipped=len(done),
        wall_s=clock.now() - t0,
        out=str(out),
    )
