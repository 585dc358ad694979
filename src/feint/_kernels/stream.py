"""The random stream of the numba kernels: xoshiro256+ seeded by splitmix64 (Blackman & Vigna).

A small, fast, reproducible generator: :func:`seed_state` expands a seed into four words, which a
kernel then holds in local variables (:data:`Rng`) and advances with :func:`step`, so a stream
depends only on its seed, never on numba's global generator or on threads. :func:`unit`,
:func:`below32` and :func:`popcount64` turn an output into the draws Algorithm 3.1 and the
annealer make.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from feint._kernels._cache import dependency_sources, drop_stale_cache, source_fingerprint

#: The generator's state, four words held in registers through a hot loop.
Rng = tuple[np.uint64, np.uint64, np.uint64, np.uint64]

_U64 = np.uint64


@njit(cache=True, nogil=True, inline="always")
def _rotl(x: np.uint64, k: int) -> np.uint64:
    return (x << _U64(k)) | (x >> _U64(64 - k))


@njit(cache=True, nogil=True)
def seed_state(seed: int) -> np.ndarray:
    """A xoshiro256+ state from any integer seed (splitmix64 expansion)."""
    state = np.empty(4, np.uint64)
    z = _U64(seed & 0xFFFFFFFFFFFFFFFF)
    for k in range(4):
        z = z + _U64(0x9E3779B97F4A7C15)
        x = z
        x = (x ^ (x >> _U64(30))) * _U64(0xBF58476D1CE4E5B9)
        x = (x ^ (x >> _U64(27))) * _U64(0x94D049BB133111EB)
        state[k] = x ^ (x >> _U64(31))
    return state


@njit(cache=True, nogil=True, inline="always")
def step(
    s0: np.uint64, s1: np.uint64, s2: np.uint64, s3: np.uint64
) -> tuple[np.uint64, np.uint64, np.uint64, np.uint64, np.uint64]:
    """One xoshiro256+ step on a state held in four scalars (which stay in registers in the
    hot loop, where an array state went through memory on every draw): ``(output, state)``."""
    result = s0 + s3
    t = s1 << _U64(17)
    s2 ^= s0
    s3 ^= s1
    s1 ^= s2
    s0 ^= s3
    s2 ^= t
    s3 = _rotl(s3, 45)
    return result, s0, s1, s2, s3


@njit(cache=True, nogil=True, inline="always")
def unit(r: np.uint64) -> float:
    """A float uniform on [0, 1) from the 53 high bits of an output."""
    return float(r >> _U64(11)) * (1.0 / 9007199254740992.0)


@njit(cache=True, nogil=True, inline="always")
def below32(r32: np.uint64, n: int) -> int:
    """An integer uniform on {0, …, n-1} from 32 random bits ``r32 < 2**32``, for
    1 <= n < 2**32 (Lemire's multiply-shift; the bias is at most n / 2**32, below 1e-8 for the
    sizes used here). An output's two halves give two independent draws."""
    return int((r32 * _U64(n)) >> _U64(32))


_LOW32 = _U64(0xFFFFFFFF)


@njit(cache=True, nogil=True, inline="always")
def popcount64(x: np.uint64) -> int:
    """The number of set bits of ``x`` (SWAR; LLVM emits one ``popcnt`` where it can)."""
    x = x - ((x >> _U64(1)) & _U64(0x5555555555555555))
    x = (x & _U64(0x3333333333333333)) + ((x >> _U64(2)) & _U64(0x3333333333333333))
    x = (x + (x >> _U64(4))) & _U64(0x0F0F0F0F0F0F0F0F)
    return int((x * _U64(0x0101010101010101)) >> _U64(56))


# ---------------------------------------------------------------------------------------------
# The cache

#: The sources this module's compiled code depends on besides its own.
SOURCES = dependency_sources()
_DEPENDENCIES = source_fingerprint(*SOURCES)


@njit(cache=True, nogil=True)
def _built_with() -> int:
    """:data:`_DEPENDENCIES` as it was when the cached code was compiled."""
    return _DEPENDENCIES


drop_stale_cache(globals(), _built_with, _DEPENDENCIES)
