"""Sweeps (thesis §4.1): spec validation, reproducible executions, local pool and Dask runs,
resume after a real SIGKILL, and the analysis tables."""

from __future__ import annotations

import json
import math
import os
import re
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

from feint.core.errors import FeintError
from feint.core.report import Report
from feint.core.scenario import load_scenario
from feint.study.analysis import (
    AnalysisReport,
    ExactReference,
    analyze,
    correlation_table,
    exact_reference,
    findings,
)
from feint.study.sweep import (
    ResultStore,
    SweepReport,
    execution_seed,
    executions,
    load_sweep,
    run_batch,
    run_sweep,
)

ROOT = Path(__file__).resolve().parents[2]
QUICK = ROOT / "experiments" / "factor-study-quick.yaml"
FULL = ROOT / "experiments" / "factor-study.yaml"


def test_full_study_is_table_4_1() -> None:
    """6 x 9 x 5 x 5 x 5 grid points x 10 repetitions = 67,500 executions."""
    spec = load_sweep(FULL)
    sizes = {name: len(v) for name, v in spec.factors}
    assert sizes == {
        "deception_probability": 6,
        "endurance": 9,
        "spacing": 5,
        "loiter": 5,
        "budget_seconds": 5,
    }
    assert spec.total == 67_500 and spec.rate == 66_581
    t_c_total = spec.repetitions * (spec.points // 5) * sum(dict(spec.factors)["budget_seconds"])
    assert t_c_total == 249_750  # the thesis's "249,750 executions" are seconds of T_c


def test_the_quick_study_keeps_its_rows() -> None:
    """The factor study is thesis §4.1's experiment on Algorithm 3.1 as written: point masses
    and reject-only spacing, whatever vehicle block or spacing default the scenario and the
    planner have. The quick study's rows (but for their wall times) stay those of
    ``tests/study/factor-study-quick-rows.json``, so its tables do not move."""
    spec = load_sweep(QUICK)
    rows = run_batch(spec, list(executions(spec)))
    expected = json.loads((ROOT / "tests" / "study" / "factor-study-quick-rows.json").read_text())
    assert load_scenario("urban-sample").airframe is not None  # the vehicle block is ignored
    assert [{k: v for k, v in r.items() if k != "wall_s"} for r in rows] == expected


def test_executions_are_reproducible_on_their_own(tmp_path: Path) -> None:
    """An execution's row depends on its index and the master seed only."""
    spec = load_sweep(QUICK)
    ex = list(executions(spec))
    assert [e.index for e in ex] == list(range(spec.total))
    assert len({execution_seed(spec, e.index) for e in ex}) == spec.total
    alone = run_batch(spec, [ex[5]])
    among = run_batch(spec, ex[3:7])
    assert alone[0] == {**among[2], "wall_s": alone[0]["wall_s"]}


@pytest.mark.parametrize(
    "text, field",
    [
        (
            "format: feint-sweep/1\nname: x\nscenario: urban-sample\nfactors: {speedy: [1]}\n",
            "factors.speedy: unknown factor",
        ),
        (
            "format: feint-sweep/1\nname: x\nscenario: urban-sample\nfactors: {spacing: [a]}\n",
            "factors.spacing[0]: expected a number",
        ),
        (
            "format: feint-sweep/1\nname: x\nscenario: nowhere\nfactors: {spacing: [1]}\n",
            "scenario",
        ),
        (
            "format: feint-sweep/1\nname: x\nscenario: urban-sample\nfactors: {spacing: [1]}\n"
            "repetitions: 0\n",
            "repetitions",
        ),
        ("name: x\n", "format"),
        # values the scenario's own rules refuse, named by their place in the grid
        (
            "format: feint-sweep/1\nname: x\nscenario: urban-sample\n"
            "factors: {endurance: [3000, -5]}\n",
            "factors.endurance[1]: -5 is not allowed: agents.endurance: must be > 0",
        ),
        (
            "format: feint-sweep/1\nname: x\nscenario: urban-sample\n"
            "factors: {deception_probability: [1.5]}\n",
            "factors.deception_probability[0]: 1.5 is not allowed",
        ),
        (
            "format: feint-sweep/1\nname: x\nscenario: urban-sample\n"
            "factors: {budget_seconds: [0.5, 0]}\n",
            "factors.budget_seconds[1]: 0 is not allowed",
        ),
        # the scenarios' strict YAML: a duplicate key (which used to keep the last value) and
        # anchors or aliases are refused
        (
            "format: feint-sweep/1\nname: x\nscenario: urban-sample\nfactors: {spacing: [1]}\n"
            "seed: 1\nseed: 2\n",
            "seed: duplicate key at line 6, column 1",
        ),
        (
            "format: feint-sweep/1\nname: &n x\nscenario: *n\nfactors: {spacing: [1]}\n",
            "sweep: YAML aliases and anchors are not allowed (line 2, column 7)",
        ),
        ("format: feint-sweep/2\n", "format: expected 'feint-sweep/1', got 'feint-sweep/2'"),
        (
            "format: feint-sweep/1\nname: x\nscenario: urban-sample\nfactors: {spacing: [1]}\n"
            "budget: gpu\n",
            "budget: input should be 'iterations' or 'wall', got 'gpu'",
        ),
    ],
)
def test_bad_specs(text: str, field: str, tmp_path: Path) -> None:
    p = tmp_path / "s.yaml"
    p.write_text(text)
    with pytest.raises(FeintError, match=re.escape(field)):
        load_sweep(p)
    # the command line: one line naming the field, exit 2, no results folder
    out = tmp_path / "res"
    cmd = [sys.executable, "-m", "feint.cli", "sweep", str(p), "-o", str(out), "--no-progress"]
    run = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert run.returncode == 2
    assert run.stderr.count("\n") == 1 and field.split(":")[0] in run.stderr
    assert not out.exists()


def test_parts_are_written_through_a_temporary(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A part is written whole under a temporary .part-*.tmp name (the name a later run
    deletes when a killed run left one) and renamed; nothing else stays in the folder."""
    import pyarrow.parquet as pq

    written: list[Path] = []
    real = pq.write_table

    def spy(table: object, where: str | Path, **kw: object) -> None:
        written.append(Path(where))
        real(table, where, **kw)

    monkeypatch.setattr(pq, "write_table", spy)
    store = ResultStore(tmp_path / "res")
    final = store.write([{"index": 7, "correlation": 0.5}], {"stream": 1})
    assert final.name == "part-000000007.parquet"
    (tmp,) = written
    assert tmp.parent == final.parent and tmp.match(".part-000000007.parquet.*.tmp")
    assert [p.name for p in (tmp_path / "res").iterdir()] == [final.name]
    assert store.finished() == {7} and store.provenances() == {final: {"stream": 1}}


def test_local_sweep_and_analysis(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    spec = load_sweep(QUICK)
    out = tmp_path / "res"
    summary = run_sweep(spec, out, workers=2)
    assert isinstance(summary, SweepReport) and isinstance(summary, Report)
    assert (summary.executions, summary.ran, summary.skipped) == (spec.total, spec.total, 0)
    assert (
        summary.to_dict()["out"] == str(out) and "ran 16, skipped 0" in summary.summary_lines()[0]
    )
    df = ResultStore(out).read()
    assert list(df["index"]) == list(range(spec.total))
    assert set(df["candidates"]) == {round(0.05 * 66581), round(0.1 * 66581)}
    assert (df["met_spacing"] <= df["met_endurance"]).all()
    assert ((df["converged"] == 1) == (df["met_spacing"] > 0)).all()
    with pytest.raises(FeintError, match="already holds results"):
        run_sweep(spec, out, workers=2)
    again = run_sweep(spec, out, workers=2, resume=True)
    assert (again.ran, again.skipped) == (0, spec.total)
    sc = load_scenario(spec.scenario)
    report = analyze(df, tmp_path / "tables", scenario=sc)
    assert isinstance(report, AnalysisReport) and report.executions == spec.total
    assert [t.stem for t in report.tables] == ["table-4-2", "table-4-3"][: len(report.tables)]
    assert (tmp_path / "tables" / "table-4-2.md").exists()
    found = report.findings
    # per t_v: T1/T2 and one agent's L(p_r)/v + |V_A| t_v, by hand from the scenario
    assert [v.loiter for v in found.by_loiter] == [120.0]
    ref = (
        sum(math.dist(sc.nodes[u], sc.nodes[v]) for u, v in sc.reference_edges) / sc.agents[0].speed
    )
    for v in found.by_loiter:
        bound = ref + len(sc.areas_of_interest) * v.loiter
        assert v.one_agent_bound == pytest.approx(bound)
    readme = (tmp_path / "tables" / "README.md").read_text()
    assert "one agent's L(p_r)/v" in readme and readme == report.to_markdown()
    assert readme.startswith("## Findings\n\n- T1 (largest T_max that never converges): ")
    assert (tmp_path / "tables" / "convergence-pn.png").exists()
    assert set(found.convergence_by_T_max) == {3000.0, 4800.0}
    stored = json.loads((tmp_path / "tables" / "findings.json").read_text())
    assert stored == json.loads(json.dumps(found.findings_json()))
    assert set(stored["by_loiter"]) == {"120"}
    assert list(stored) == ["convergence_by_T_max", "T1", "T2", "by_loiter"]
    table = correlation_table(df)
    assert table.loc["budget_seconds", "candidates"] == pytest.approx(1.0)
    # the same analysis from the results folder, by the command line; the exact minimum needs
    # the scenario, named as the parameter
    from feint.cli import main

    with pytest.raises(SystemExit) as info:
        main(["analyze", str(out), "-o", str(tmp_path / "cli")])
    assert info.value.code == 0
    assert f"{spec.total} executions analysed" in capsys.readouterr().err
    plain = analyze(out, tmp_path / "lib")  # without the scenario: no one-agent bound
    assert (tmp_path / "cli" / "README.md").read_text() == plain.to_markdown()
    assert "one agent's" not in plain.to_markdown()
    with pytest.raises(FeintError) as err:
        analyze(out, tmp_path / "x", exact_time_limit=5.0)
    assert err.value.field == "scenario"


def test_findings_beside_the_exact_minimum() -> None:
    """N × T1 is read against Problem 1's minimum: both in the findings, JSON and Markdown."""
    df = pd.DataFrame(
        {
            "endurance": [1000.0, 1000.0, 2000.0, 2000.0, 3000.0],
            "loiter": [60.0, 60.0, 60.0, 60.0, 60.0],
            "converged": [0, 0, 1, 0, 1],
        }
    )
    exact = ExactReference("optimal", 1500.0, 1500.0, 2)
    found = findings(df, exact=exact)
    assert (found.T1, found.T2, found.N_times_T1) == (1000.0, 3000.0, 2000.0)
    assert found.convergence_by_T_max == {1000.0: 0.0, 2000.0: 0.5, 3000.0: 1.0}
    data = found.findings_json()
    assert data["exact"] == {"status": "optimal", "objective": 1500.0, "bound": 1500.0, "agents": 2}
    assert data["N_times_T1"] == 2000.0 and data["by_loiter"] == {
        "60": {"T1": 1000.0, "T2": 3000.0}
    }
    text = found.to_markdown()
    assert "- Problem 1 (min–max airborne time, optimal): 1500.0 s (bound 1500.0)" in text
    assert "N × T1 = 2000.0" in text and "t_v = 60 s: T1 = 1000.0, T2 = 3000.0" in text
    assert findings(df.drop(columns=["endurance"])).findings_json() == {}


def test_exact_reference_solves_problem_1() -> None:
    """Problem 1 by MILP on toy-game (solved in well under a second; the limit is a hang
    guard): its minimum, bound and fleet, as the findings show them."""
    from feint.core.result import Status

    sc = load_scenario("toy-game")
    exact = exact_reference(sc, time_limit=600.0)
    assert exact.agents == len(sc.agents) and exact.status in {str(s) for s in Status}
    with pytest.raises(FeintError) as err:
        exact_reference(sc, time_limit=0.0)
    assert err.value.field == "time_limit"
    with pytest.raises(FeintError) as err:
        analyze(pd.DataFrame(), "unused", scenario=sc, exact_time_limit=-1.0)
    assert err.value.field == "exact_time_limit"


def test_bad_workers_name_the_parameter(tmp_path: Path) -> None:
    with pytest.raises(FeintError) as err:
        run_sweep(load_sweep(QUICK), tmp_path / "res", workers=0)
    assert err.value.field == "workers" and not (tmp_path / "res").exists()
    with pytest.raises(FeintError, match="^workers: give workers or a scheduler, not both"):
        run_sweep(load_sweep(QUICK), tmp_path / "res", workers=1, scheduler="tcp://127.0.0.1:1")
    assert not (tmp_path / "res").exists()


def test_dask_local_cluster_gives_the_same_results(tmp_path: Path) -> None:
    """The same spec on a real distributed.LocalCluster stores the same rows."""
    from distributed import LocalCluster

    spec = load_sweep(QUICK)
    run_sweep(spec, tmp_path / "local", workers=2)
    with LocalCluster(
        n_workers=2, threads_per_worker=1, host="127.0.0.1", dashboard_address=None
    ) as cluster:
        run_sweep(spec, tmp_path / "dask", scheduler=cluster.scheduler_address)
    cols = [c for c in ResultStore(tmp_path / "local").read().columns if c != "wall_s"]
    a = ResultStore(tmp_path / "local").read()[cols]
    b = ResultStore(tmp_path / "dask").read()[cols]
    pd.testing.assert_frame_equal(a, b)


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _wait_for_port(port: int, proc: subprocess.Popen[bytes], guard_s: float = 120.0) -> None:
    """Until ``proc`` listens on ``port`` (the guard only keeps a broken start from hanging
    the test): the sweep's client then connects at once, however slow the start was."""
    deadline = time.monotonic() + guard_s
    while time.monotonic() < deadline and proc.poll() is None:
        with socket.socket() as s:
            if s.connect_ex(("127.0.0.1", port)) == 0:
                return
        time.sleep(0.1)
    raise AssertionError(f"nothing listens on port {port} (exit code {proc.poll()})")


def test_dask_scheduler_and_worker_processes(tmp_path: Path) -> None:
    """`dask scheduler` and `dask worker` started as processes on 127.0.0.1, then stopped."""
    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    bindir = Path(sys.executable).parent
    dask = str(bindir / "dask")
    sched = subprocess.Popen(
        [dask, "scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    procs = [sched]
    try:
        _wait_for_port(port, sched)
        worker = subprocess.Popen(
            [dask, "worker", address, "--nworkers", "1", "--nthreads", "1", "--no-dashboard"],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        procs.insert(0, worker)
        spec = load_sweep(QUICK)
        summary = run_sweep(spec, tmp_path / "res", scheduler=address)
        assert summary.ran == spec.total
        assert len(ResultStore(tmp_path / "res").read()) == spec.total
    finally:
        for proc in procs:
            proc.terminate()
            try:
                proc.wait(timeout=20)
            except subprocess.TimeoutExpired:
                proc.kill()


def test_killed_sweep_resumes_without_loss(tmp_path: Path) -> None:
    """SIGKILL a real `feint sweep` once some batches are stored; every stored part stays
    readable, and --resume completes the study with each execution exactly once. The
    executions run on a wall-clock budget (0.5–1 s each), so the kill lands mid-study
    whatever the kernel's speed (with an iteration budget a fast kernel can finish all 32
    before the third part is seen)."""
    spec_file = tmp_path / "spec.yaml"
    spec_file.write_text(
        QUICK.read_text()
        .replace("budget_seconds: [0.05, 0.1]", "budget_seconds: [0.5, 1.0]")
        .replace("budget: iterations", "budget: wall")
        .replace("repetitions: 2", "repetitions: 4")
        .replace("batch: 2", "batch: 1")
    )
    assert "budget: wall" in spec_file.read_text()
    out = tmp_path / "res"
    cmd = [
        sys.executable,
        "-m",
        "feint.cli",
        "sweep",
        str(spec_file),
        "-o",
        str(out),
        "--workers",
        "2",
        "--no-progress",
    ]
    proc = subprocess.Popen(
        cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True
    )
    deadline = time.time() + 600  # a guard against a hang, not a timing assertion
    while time.time() < deadline and len(list(out.glob("part-*.parquet"))) < 3:
        time.sleep(0.1)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    store = ResultStore(out)
    stored = store.finished()
    spec = load_sweep(spec_file)
    assert 3 <= len(stored) < spec.total
    store.read()  # every part is a whole Parquet file
    summary = run_sweep(spec, out, workers=2, resume=True)
    assert summary.skipped == len(stored)
    df = store.read()
    assert sorted(df["index"]) == list(range(spec.total))


def test_errors_cross_process_boundaries() -> None:
    """A FeintError raised in a worker process is pickled back to the sweep unchanged."""
    import pickle

    err = pickle.loads(pickle.dumps(FeintError("factors.spacing[0]", "must be >= 0")))
    assert isinstance(err, FeintError)
    assert (err.field, err.detail, str(err)) == (
        "factors.spacing[0]",
        "must be >= 0",
        "factors.spacing[0]: must be >= 0",
    )


def test_interrupted_sweep_stops_at_once(tmp_path: Path) -> None:
    """Ctrl-C (SIGINT to the sweep's whole process group) stops a real `feint sweep` with exit
    130 and no process of it left, without running the batches still queued (fewer than half
    the executions are stored); the stored parts stay readable (resuming them is the SIGKILL
    test's). The executions run on a wall-clock budget of 1-2 s each, so that half of them take
    16 s or more on two cores however fast the kernel is (with an iteration budget a fast kernel
    could finish them before the interrupt lands). The waits' timeouts are guards against a
    hung test, not timing assertions."""
    spec_file = tmp_path / "spec.yaml"
    spec_file.write_text(
        QUICK.read_text()
        .replace("budget_seconds: [0.05, 0.1]", "budget_seconds: [1.0, 2.0]")
        .replace("budget: iterations", "budget: wall")
        .replace("repetitions: 2", "repetitions: 8")
        .replace("batch: 2", "batch: 1")
    )
    assert "budget: wall" in spec_file.read_text()
    out = tmp_path / "res"
    cmd = [sys.executable, "-m", "feint.cli", "sweep", str(spec_file), "-o", str(out)]
    cmd += ["--workers", "2", "--no-progress"]
    proc = subprocess.Popen(
        cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, start_new_session=True
    )
    deadline = time.time() + 120
    while time.time() < deadline and len(list(out.glob("part-*.parquet"))) < 2:
        time.sleep(0.1)
    stored_before = len(list(out.glob("part-*.parquet")))
    os.killpg(proc.pid, signal.SIGINT)
    try:
        rc = proc.wait(timeout=60)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    assert proc.stderr is not None
    assert rc == 130, proc.stderr.read()
    gone_by = time.time() + 60  # no process of the group outlives the sweep (helpers such as
    while time.time() < gone_by:  # multiprocessing's resource tracker may take a moment)
        try:
            os.killpg(proc.pid, 0)
        except ProcessLookupError:
            break
        time.sleep(0.05)
    with pytest.raises(ProcessLookupError):
        os.killpg(proc.pid, 0)
    store = ResultStore(out)
    stored = store.finished()
    spec = load_sweep(spec_file)
    assert stored_before <= len(stored) < spec.total / 2
    store.read()  # every part is a whole Parquet file


def test_base_scenario_is_parsed_once_per_process_and_again_when_its_file_changes(
    tmp_path: Path,
) -> None:
    from feint.study.sweep import base_scenario

    path = tmp_path / "mission.yaml"
    text = (Path(__file__).parents[2] / "scenarios" / "fig-2-13.yaml").read_text()
    path.write_text(text)
    first = base_scenario(str(path))
    assert base_scenario(str(path)) is first  # cached: no second parse
    path.write_text(text.replace("\nname: ", "\nname: renamed-", 1))
    os.utime(path, ns=(path.stat().st_atime_ns, path.stat().st_mtime_ns + 1_000_000))
    again = base_scenario(str(path))
    assert again is not first and again.name == "renamed-" + first.name


def test_resume_refuses_rows_of_another_stream_or_spec(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Every part records the random stream and the spec that drew it; --resume into results
    of another stream, another grid or an older feint stops with exit 2 before running."""
    import dataclasses

    import pyarrow.parquet as pq

    from feint.cli import main
    from feint.planning.randomized.paths import STREAM
    from feint.study.sweep import provenance

    spec = load_sweep(QUICK)
    out = tmp_path / "res"
    run_sweep(spec, out, workers=1)
    store = ResultStore(out)
    assert set(map(str, store.provenances().values())) == {str(provenance(spec))}
    assert provenance(spec)["stream"] == STREAM
    assert run_sweep(spec, out, workers=1, resume=True).ran == 0
    other = dataclasses.replace(spec, seed=spec.seed + 1)
    assert provenance(other)["spec"] != provenance(spec)["spec"]
    assert provenance(dataclasses.replace(spec, batch=spec.batch + 1)) == provenance(spec)
    with pytest.raises(FeintError, match=r"resume.*for spec") as err:
        run_sweep(other, out, workers=1, resume=True)
    assert err.value.field == "resume"
    # a part from an older feint (no provenance): refused, named, nothing written
    first = store.parts()[0]
    pq.write_table(pq.read_table(first).replace_schema_metadata({}), first)
    before = sorted(p.name for p in out.iterdir())
    with pytest.raises(SystemExit) as info:
        main(["sweep", str(QUICK), "-o", str(out), "--resume", "--workers", "1"])
    err_text = capsys.readouterr().err
    lines = err_text.strip().splitlines()  # the error alone: the heading waits for the work
    assert info.value.code == 2 and len(lines) == 1
    assert lines[0].startswith("feint: error: --resume: ")  # the parameter, as its flag
    assert "without provenance" in lines[0]
    assert sorted(p.name for p in out.iterdir()) == before
