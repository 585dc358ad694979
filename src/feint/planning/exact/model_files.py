"""The model files ``write_model`` writes: MPS or CPLEX LP for the MILP, CP-SAT's protocol
buffer (binary, or text for ``.pbtxt``). Plain data and one check, so that the method table
and the command line can read them without importing a solver."""

from __future__ import annotations

from pathlib import Path

from feint.core.errors import FeintError

MILP_FORMATS = (".mps", ".lp")
CPSAT_FORMATS = (".pb", ".pbtxt")


def check_model_file(path: str | Path, formats: tuple[str, ...], method: str) -> None:
    """``write_model``, checked before any solving: a suffix the method writes, an existing
    folder."""
    p = Path(path)
    if p.suffix.lower() not in formats:
        raise FeintError(
            "write_model", f"{path}: method {method!r} writes {' or '.join(formats)} files"
        )
    if not p.parent.is_dir():
        raise FeintError("write_model", f"{path}: folder {str(p.parent)!r} does not exist")
