"""The one exception type users can cause, and the exit codes of docs/formats.md §4."""

from __future__ import annotations

EXIT_OK = 0
EXIT_VIOLATIONS = 1
EXIT_BAD_INPUT = 2
EXIT_NOT_FOUND = 3
EXIT_INFEASIBLE = 4


class FeintError(Exception):
    """Bad input a user can cause: a malformed scenario or plan, an unknown node, a bad option.

    The message is one line that starts with the field path at fault, e.g.
    ``deception_routes[2][4]: unknown node 'd9'``. The command line prints it and exits 2.
    """

    def __init__(self, field: str, message: str) -> None:
        self.field = field
        self.detail = message
        super().__init__(f"{field}: {message}" if field else message)

    def __reduce__(self) -> tuple[type[FeintError], tuple[str, str]]:
        # picklable with its two arguments: an error raised in a sweep's worker process
        # reaches the parent as itself (the default pickling would call __init__ with one)
        return (type(self), (self.field, self.detail))


class Unanswered(Exception):
    """A well-posed request that ends without an answer: none within the budget (exit 3) or
    none at all, proven (exit 4). Not bad input: the command line exits with
    :attr:`exit_code` and says why in one line."""

    @property
    def exit_code(self) -> int:
        return EXIT_NOT_FOUND
