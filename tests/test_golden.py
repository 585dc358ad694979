"""Behaviour unchanged whatever the code's shape: one plan file per method (``tests/golden/``,
from a fixed scenario, seed and iteration budget or a run to the proof) is made again and must
be the same byte for byte, but for the fields that read the machine's clock."""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.golden.cases import CASES, plan_text

HERE = Path(__file__).parent / "golden"


@pytest.mark.parametrize("case", sorted(CASES))
def test_the_plan_file_is_the_golden_one(case: str) -> None:
    expected = (HERE / f"{case}.json").read_text()
    assert plan_text(case) == expected, f"{case}: the plan file changed (tests/golden/cases.py)"


def test_every_method_has_a_golden_case() -> None:
    from feint.planning.methods import METHODS

    assert {method for _, method, _ in CASES.values()} == set(METHODS)
