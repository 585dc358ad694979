"""The golden cases: one (scenario, method, seed, budget) per method whose plan file must stay
the same, byte for byte but for the wall times, whatever the package layout. Each budget is an
iteration budget or a run to the proof, never a time limit, so the plan does not depend on the
machine's speed."""

from __future__ import annotations

import json
import re
from typing import Any

#: name → (scenario, method, options)
CASES: dict[str, tuple[str, str, dict[str, Any]]] = {
    # the randomized plans are the same on any number of workers, but record the number
    "anneal-urban": ("urban-sample", "randomized", {"seed": 3, "iterations": 8000, "workers": 2}),
    "thesis-urban": (
        "urban-sample",
        "randomized",
        {"seed": 5, "iterations": 20000, "score": "thesis", "workers": 2},
    ),
    "milp-hexagon": ("toy-hexagon", "milp", {"seed": 1, "objective": "time"}),
    "cpsat-hexagon": ("toy-hexagon", "cpsat", {"seed": 1, "objective": "cost", "workers": 1}),
    "recursive-fig": ("fig-2-13", "recursive", {"objective": "time"}),
    "exhaustive-fig": ("fig-2-13", "exhaustive", {"objective": "time"}),
    "game-toy": ("toy-game", "game", {"seed": 4}),
}

#: the keys that hold seconds of the machine's clock, not of the mission
_WALL = re.compile(r'("(?:[a-z_]*wall_s|start_s|elapsed_s)": )[-0-9.e+]+')


def normalised(text: str) -> str:
    """A plan file's text with every reading of the machine's clock zeroed."""
    return _WALL.sub(r"\g<1>0", text)


def plan_text(case: str) -> str:
    """The plan file of ``case`` as ``feint plan -o`` writes it, wall times zeroed."""
    import tempfile
    from pathlib import Path

    import feint

    scenario, method, options = CASES[case]
    result = feint.plan(feint.load_scenario(scenario), method, **options)
    assert result.plan is not None
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "plan.json"
        feint.write_plan(result.plan, out)
        return normalised(out.read_text())


if __name__ == "__main__":
    import sys
    from pathlib import Path

    here = Path(__file__).parent
    for name in sys.argv[1:] or CASES:
        text = plan_text(name)
        (here / f"{name}.json").write_text(text)
        print(name, len(text), json.loads(text)["solver"]["status"])
