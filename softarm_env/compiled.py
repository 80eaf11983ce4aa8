"""The one way the package compiles a loop: numba's njit, its machine code cached on disk.

Floating point follows numpy's (IEEE) rules: a division by zero gives inf or NaN, as in the
numpy references beside each kernel, rather than raising (numba's `error_model="numpy"`).

numba keeps the cache next to the source (`__pycache__`) or, where that cannot be written,
in the user's cache folder (or `$NUMBA_CACHE_DIR`). Where neither can be written it refuses
to cache at all; the loop is then compiled once per process instead (a few seconds at the
first step) rather than failing the import.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TypeVar

from numba import njit

F = TypeVar("F", bound=Callable)


def compiled(fn: F) -> F:
    """njit(fn), nogil, numpy's error model, cached on disk when a cache folder can be written."""
    try:
        return njit(cache=True, nogil=True, error_model="numpy")(fn)
    except RuntimeError:  # "cannot cache function ...: no locator available"
        return njit(nogil=True, error_model="numpy")(fn)
