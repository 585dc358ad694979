"""The plans of the ambush game (thesis §3.2): which plans an evaluation makes, the seed of
each, and the worker that makes and checks them.

An evaluation makes K *test plans* with the scenario's reference and T *training plans* under
each hypothesis "route h is the reference" (:func:`feint.evaluation.observers.swap_reference`).
Each plan is a :class:`Job`; its seed is a function of the master seed, its kind, hypothesis
and number alone (:func:`plan_seed`), so a plan is the same whichever process makes it and
whenever. :func:`run_jobs` makes a batch of jobs (a top-level function, for process pools and
Dask) and returns one stored row per plan; :func:`provenance` is what the stored rows depend on
besides their index, so that a resumed evaluation never mixes plans of another set-up.
"""

from __future__ import annotations

import functools
import hashlib
import json
import tempfile
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from feint.core import clock
from feint.core.errors import FeintError
from feint.core.plan import Plan
from feint.core.scenario import Scenario, scenario_from_dict
from feint.evaluation.observers import swap_reference

if TYPE_CHECKING:
    from feint.core.graph import EnvironmentGraph

#: The kind of a plan: a test plan (the scenario's reference) or a training plan (a hypothesis).
TEST, TRAIN = 0, 1
#: Store index of a plan: tests 0..K-1, training plans of hypothesis h from (h + 1) * BLOCK.
BLOCK = 1_000_000

#: ``planner(scenario, seed) -> Plan | None``: a stand-in for a method (tests, experiments).
Planner = Callable[[Scenario, int], "Plan | None"]


def plan_seed(seed: int, kind: int, hypothesis: int, index: int) -> int:
    """The seed of one plan: a function of the master seed, test/training, hypothesis and index
    only (``SeedSequence(entropy=seed, spawn_key=(kind, hypothesis, index))``)."""
    ss = np.random.SeedSequence(entropy=seed, spawn_key=(kind, hypothesis, index))
    return int(ss.generate_state(1, np.uint64)[0] >> np.uint64(1))


def sight_seed(seed: int, kind: int, hypothesis: int, index: int) -> np.random.Generator:
    """The generator of the observers' draws (q < 1) on one plan."""
    return np.random.default_rng(
        np.random.SeedSequence(entropy=seed, spawn_key=(2, kind, hypothesis, index))
    )


def check_count(name: str, value: Any, low: int) -> int:
    """A count of plans (or of workers) in ``low``..BLOCK - 1; else :class:`FeintError` naming
    the parameter ``name``."""
    if isinstance(value, bool) or not isinstance(value, int) or not low <= value < BLOCK:
        raise FeintError(name, f"must be an integer in {low}..{BLOCK - 1}, got {value!r}")
    return value


@dataclass(frozen=True)
class Job:
    """One plan to make: test (``kind`` 0, the true reference) or training (``kind`` 1, under
    ``hypothesis``), the ``number``-th of its kind, stored under ``index``."""

    kind: int
    hypothesis: int
    number: int

    @property
    def index(self) -> int:
        if self.kind == TEST:
            return self.number
        return (self.hypothesis + 1) * BLOCK + self.number


def jobs(plans: int, train: int, routes: int) -> list[Job]:
    """The K test plans, then T training plans under each of the ``routes`` hypotheses."""
    return [Job(TEST, 0, k) for k in range(plans)] + [
        Job(TRAIN, h, k) for h in range(routes) for k in range(train)
    ]


@dataclass(frozen=True)
class PlanSetup:
    """What a worker needs to make plans: plain data (a scenario pickles as its mapping)."""

    scenario: dict[str, Any]
    method: str
    options: dict[str, Any]
    seed: int
    planner: Planner | None = None
    # the scenario itself when running in this process (no pickling, no re-parsing)
    local: Scenario | None = field(default=None, compare=False)


@functools.lru_cache(maxsize=4)
def _scenario_of(text: str) -> Scenario:
    return scenario_from_dict(json.loads(text))


def plan_options(names: Sequence[str], seed: int, given: Mapping[str, Any]) -> dict[str, Any]:
    """The options of one plan: its seed, and one worker (one CPU core: the plans run in
    parallel across processes), where the method takes them; then the options the caller gave
    (a method that refuses one raises :class:`FeintError`)."""
    out = dict(given)
    if "seed" in names:
        out["seed"] = seed
    if "workers" in names:
        out["workers"] = 1
    return out


def _make_plan(
    setup: PlanSetup,
    names: Sequence[str],
    job: Job,
    scenario: Scenario,
    graph: EnvironmentGraph,
    seed: int,
) -> tuple[Plan | None, str]:
    """One plan of ``job`` and the status its planner gave."""
    from feint.planning.methods import plan as method_plan

    if setup.planner is not None:
        found = setup.planner(scenario, seed)
        return found, "feasible" if found is not None else "not_found"
    try:
        res = method_plan(scenario, setup.method, graph, **plan_options(names, seed, setup.options))
    except FeintError as exc:
        if job.kind == TEST:
            raise
        # a hypothesis the method cannot take (e.g. the recursive method's stages around a
        # swapped reference): no training plan under it, as the report says
        return None, f"refused: {exc}"
    return (res.plan if res.status.has_plan else None), str(res.status)


def run_jobs(setup: PlanSetup, batch: Sequence[Job]) -> list[dict[str, Any]]:
    """Make the plans of ``batch`` one after the other (a top-level function, for process
    pools and Dask); each row holds the plan as JSON and what :func:`check_plan` found."""
    from feint.core.graph import build_graph
    from feint.evaluation.check import check_plan
    from feint.planning.methods import get_method

    base = setup.local if setup.local is not None else _scenario_of(json.dumps(setup.scenario))
    names = get_method(setup.method).params.names() if setup.planner is None else ()
    rows = []
    for job in batch:
        scenario = swap_reference(base, job.hypothesis)
        graph = build_graph(scenario)
        seed = plan_seed(setup.seed, job.kind, job.hypothesis, job.number)
        t0 = clock.now()
        found, status = _make_plan(setup, names, job, scenario, graph, seed)
        wall = clock.now() - t0
        valid = feasible = False
        if found is not None:
            valid = check_plan(scenario, found, graph).valid
            feasible = bool(found.feasible)
        rows.append(
            {
                "index": job.index,
                "kind": job.kind,
                "hypothesis": job.hypothesis,
                "number": job.number,
                "seed": seed,
                "status": status,
                "found": found is not None,
                "feasible": feasible,
                "valid": valid,
                "wall_s": wall,
                "plan": found.to_json() if found is not None else "",
            }
        )
    return rows


def provenance(setup: PlanSetup) -> dict[str, Any]:
    """What a stored plan depends on besides its index: the planners' random streams, the
    scenario, method, options, master seed and planner (not K, T or q: the plans do not depend
    on them, so a resumed run may ask for more plans or another q)."""
    from feint.planning.randomized.anneal import STREAM as DECEPTIVE_STREAM
    from feint.planning.randomized.paths import STREAM

    planner = setup.planner
    key = {
        "scenario": setup.scenario,
        "method": setup.method,
        "options": {k: repr(v) for k, v in sorted(setup.options.items())},
        "seed": setup.seed,
        "planner": None if planner is None else f"{planner.__module__}.{planner.__qualname__}",
    }
    digest = hashlib.sha256(json.dumps(key, sort_keys=True).encode()).hexdigest()[:16]
    return {"stream": STREAM, "deceptive_stream": DECEPTIVE_STREAM, "spec": digest}


def make_plans(
    setup: PlanSetup,
    wanted: Sequence[Job],
    *,
    work: str | Path | None,
    resume: bool,
    workers: int | None,
    scheduler: str | None,
    progress: Callable[[int, int], None] | None,
    in_process: bool,
) -> tuple[list[dict[str, Any]], int]:
    """Make the plans ``wanted`` that ``work`` does not hold yet, each stored as one part as
    soon as it is made (:func:`feint.study.sweep.run_batches`; a temporary folder without
    ``work``); returns the stored rows of every plan wanted, in index order, and how many
    plans this call made."""
    from feint.study.sweep import open_store, run_batches

    with tempfile.TemporaryDirectory(prefix="feint-evaluate-") as scratch:
        origin = provenance(setup)
        store, done = open_store(work or scratch, origin, resume=resume, option="work")
        todo = [j for j in wanted if j.index not in done]
        run_batches(
            functools.partial(run_jobs, setup),
            [[j] for j in todo],
            store,
            origin,
            workers=workers,
            scheduler=scheduler,
            progress=progress,
            finished=len(wanted) - len(todo),
            total=len(wanted),
            in_process=in_process,
        )
        return read_rows(store, {j.index for j in wanted}), len(todo)


def read_rows(store: Any, wanted: set[int]) -> list[dict[str, Any]]:
    """The stored rows of the plans ``wanted`` (by index), in index order."""
    if not store.parts():
        return []
    df = store.read()
    rows = [r for r in df.to_dict("records") if int(r["index"]) in wanted]
    return sorted(rows, key=lambda r: int(r["index"]))


__all__ = [
    "BLOCK",
    "TEST",
    "TRAIN",
    "Job",
    "PlanSetup",
    "Planner",
    "check_count",
    "jobs",
    "make_plans",
    "plan_options",
    "plan_seed",
    "provenance",
    "read_rows",
    "run_jobs",
    "sight_seed",
]
