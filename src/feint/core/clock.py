"""The one clock that every budget reads: time limits, deadlines and wall times.

Library code reads the time only through :func:`now`, never ``time.perf_counter`` directly, so
that a test can drive a budget with an injected clock (:func:`use`, :class:`SteppingClock`)
instead of depending on the machine's speed. Solvers that keep their own clock (HiGHS, CP-SAT,
OR-Tools routing) are handed the seconds left on this one.

Examples
--------
>>> with use(SteppingClock(step=2.0)):
...     t0 = now()
...     now() - t0
2.0
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager

#: A clock: seconds since any fixed origin, never decreasing.
Clock = Callable[[], float]

_clock: Clock = time.perf_counter
_lock = threading.Lock()


def now() -> float:
    """Seconds on the current clock (the machine's monotonic clock unless one is injected)."""
    return _clock()


@contextmanager
def use(clock: Clock) -> Iterator[Clock]:
    """Read ``clock`` instead of the machine's within the block (this process, every thread)."""
    global _clock
    with _lock:
        previous, _clock = _clock, clock
    try:
        yield clock
    finally:
        with _lock:
            _clock = previous


class SteppingClock:
    """A clock that advances by ``step`` seconds at every reading: a budget of ``k × step``
    seconds then lasts about ``k`` readings, on any machine.

    Parameters
    ----------
    step : float
        Seconds added at each reading.
    start : float
        The first reading's time less ``step``.
    """

    def __init__(self, step: float, start: float = 0.0) -> None:
        if not step >= 0:
            raise ValueError(f"step must be >= 0, got {step!r}")
        self.step = step
        self.readings = 0
        self._t = start
        self._lock = threading.Lock()

    def __call__(self) -> float:
        with self._lock:
            self.readings += 1
            self._t += self.step
            return self._t


__all__ = ["Clock", "SteppingClock", "now", "use"]
