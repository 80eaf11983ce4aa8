"""The timed loop the benchmarks share (imported by the scripts beside it)."""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable

# wall: elapsed time; cpu: this process's CPU time, which other jobs on a shared machine
# slow far less (they still share its caches and cores' pipelines)
CLOCKS: dict[str, Callable[[], float]] = {"wall": time.perf_counter, "cpu": time.process_time}


def timed_steps(env, actions: Iterable, clock: Callable[[], float] = time.perf_counter) -> float:
    """Seconds to step `env` (reset already) through `actions`, resetting whenever an
    episode ends; the actions are made beforehand so that drawing them is not timed."""
    t0 = clock()
    for a in actions:
        *_, terminated, truncated, _ = env.step(a)
        if terminated or truncated:
            env.reset()
    return clock() - t0
