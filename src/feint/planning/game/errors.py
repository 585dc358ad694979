"""How a game ends without an answer: too large to enumerate (bad input, exit 2), out of time
(no answer within the budget, exit 3) or without a strategy for player one (proven infeasible,
exit 4).

Only :class:`GameTooLarge` is a :class:`~feint.core.errors.FeintError`: the user can fix it by
asking for a smaller game. The other two are outcomes of a well-posed game, as a method's
:class:`~feint.core.result.Status` is; they derive from :class:`GameUnsolved`, which carries
that status and so its exit code.
"""

from __future__ import annotations

from typing import ClassVar

from feint.core.errors import FeintError, Unanswered
from feint.core.result import Status, Termination


class GameTooLarge(FeintError):
    """The game's strategies or observations are too many to enumerate (``scenario``); the
    message gives the counts."""


class GameUnsolved(Unanswered):
    """A well-posed game that has no answer: :attr:`status` says which outcome it is (and its
    exit code, :attr:`exit_code`), :attr:`termination` why the solve stopped."""

    status: ClassVar[Status] = Status.NOT_FOUND
    termination: ClassVar[Termination] = Termination.UNKNOWN

    def __init__(self, message: str) -> None:
        super().__init__(message)
        self.detail = message

    @property
    def exit_code(self) -> int:
        """The exit code of :attr:`status` (docs/formats.md §4)."""
        return self.status.exit_code


class GameTimeLimit(GameUnsolved):
    """The time limit ran out before the game was solved: no answer, as a plan not found within
    its budget (:attr:`Status.NOT_FOUND`, exit 3)."""

    status = Status.NOT_FOUND
    termination = Termination.TIME_LIMIT


class InfeasibleGame(GameUnsolved):
    """No route of R can be flown: player one has no strategy (:attr:`Status.INFEASIBLE`,
    exit 4, as a plan proven infeasible)."""

    status = Status.INFEASIBLE
    termination = Termination.INFEASIBLE


__all__ = ["GameTimeLimit", "GameTooLarge", "GameUnsolved", "InfeasibleGame"]
