"""``feint plan``, ``feint methods`` and ``feint scenarios``."""

from __future__ import annotations

import sys
from typing import TYPE_CHECKING, Any

import click
from click.core import ParameterSource

from feint.cli._common import DEFAULT_SCENARIO, err, method_options, progress_bar
from feint.core.errors import EXIT_INFEASIBLE, EXIT_NOT_FOUND, EXIT_OK
from feint.planning.methods import DEFAULT_METHOD, METHODS

if TYPE_CHECKING:
    from feint.core.result import SolveResult
    from feint.core.scenario import Scenario


@click.command("plan")
@click.argument("scenario", required=False, default=DEFAULT_SCENARIO)
@click.option(
    "--method",
    "method",
    default=DEFAULT_METHOD,
    show_default=True,
    help="; ".join(f"{name}: {m.description}" for name, m in METHODS.items()) + ".",
)
# (not called "agents": an error at the scenario's field ``agents`` is not this flag's)
@click.option("--agents", "agent_count", type=int, default=None, help="Override agents.count.")
@method_options
@click.option(
    "-o",
    "--output",
    type=click.Path(dir_okay=False),
    default=None,
    help="Plan file (default: stdout).",
)
@click.option(
    "--progress/--no-progress",
    default=None,
    help="Progress bar on stderr (default: when stderr is a terminal).",
)
@click.pass_context
def plan_cmd(
    ctx: click.Context,
    /,
    scenario: str,
    method: str,
    agent_count: int | None,
    output: str | None,
    progress: bool | None,
    **given: Any,
) -> None:
    """Plan SCENARIO (a YAML file or a bundled name; default urban-sample) and write the plan.

    Each method takes the options that name it. Exit 0 with a feasible plan, 3 when none was
    found within the budget, 4 when the method proved there is none, 2 on bad input.
    """
    from feint.core.plan import write_plan
    from feint.core.scenario import load_scenario
    from feint.planning.methods import get_method
    from feint.planning.methods import plan as run_plan

    sc = load_scenario(scenario)
    if agent_count is not None:
        sc = sc.with_agent_count(agent_count)
    options = {
        name: value
        for name, value in given.items()
        if ctx.get_parameter_source(name) is ParameterSource.COMMANDLINE
    }
    m = get_method(method)
    show = sys.stderr.isatty() if progress is None else progress
    with progress_bar(show and "progress" in m.params.names()) as cb:
        if cb is not None:
            options["progress"] = cb
        result = run_plan(sc, method, **options)
    _summary(sc, result)
    if options.get("write_model"):
        err.print(f"  model written to {options['write_model']}")
    if result.exit_code == EXIT_INFEASIBLE:
        err.print("[red]proven infeasible[/]: no plan written")
        sys.exit(EXIT_INFEASIBLE)
    if result.plan is None or result.exit_code != EXIT_OK:
        err.print("[yellow]no feasible plan found within the budget[/]: no plan written")
        sys.exit(EXIT_NOT_FOUND)
    if output:
        write_plan(result.plan, output)
        err.print(f"  plan written to {output}")
    else:
        sys.stdout.write(result.plan.to_json())
    sys.exit(EXIT_OK)


def _summary(scenario: Scenario, result: SolveResult) -> None:
    # each agent type's endurance once (a mixed fleet's differ)
    endurance = " / ".join(f"{e:g}" for e in dict.fromkeys(a.endurance for a in scenario.agents))
    err.print(
        f"[bold]{scenario.name}[/]: method {result.method}, {len(scenario.agents)} agents, "
        f"endurance {endurance} s"
    )
    for line in result.summary_lines():
        err.print(f"  {line}")


@click.command("scenarios")
def scenarios_cmd() -> None:
    """List the bundled scenarios."""
    from feint.core.scenario import bundled_scenarios

    for name, desc in bundled_scenarios().items():
        click.echo(f"{name:16s} {desc}")


@click.command("methods")
def methods_cmd() -> None:
    """List the planning methods, with what each plans for of a mixed fleet where it is not
    everything (docs/formats.md §1)."""
    from feint.planning.fleet import ALL_FEATURES, FEATURES, honours
    from feint.planning.methods import methods

    for name, m in methods().items():
        flag = "" if m.is_available() else " (solver not installed)"
        ok = honours(name)
        if not ok:
            flag += " [one agent type]"
        elif ok != ALL_FEATURES:
            flag += f" [of a mixed fleet only {', '.join(FEATURES[f] for f in sorted(ok))}]"
        click.echo(f"{name:12s} {m.description}{flag}")
