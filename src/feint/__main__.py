"""``python -m feint``: the command line."""

from feint.cli import main

main()
