"""``python -m feint.cli``: the command line."""

from feint.cli import main

main()
