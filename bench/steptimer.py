"""The timed loop the benchmarks share (imported by the scripts beside it)."""

from __future__ import annotations

import time
from collections.abc import Iterable


def timed_steps(env, actions: Iterable) -> float:
    """Seconds to step `env` (reset already) through `actions`, resetting whenever an
    episode ends; the actions are made beforehand so that drawing them is not timed."""
    t0 = time.perf_counter()
    for a in actions:
        *_, terminated, truncated, _ = env.step(a)
        if terminated or truncated:
            env.reset()
    return time.perf_counter() - t0
