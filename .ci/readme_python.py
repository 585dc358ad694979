"""Print the Python blocks of README.md, one file's worth, for mypy --strict."""

import pathlib
import re

text = (pathlib.Path(__file__).resolve().parents[1] / "README.md").read_text()
print("".join(re.findall(r"```python\n(.*?)```", text, re.S)), end="")
