"""How many torch threads a process takes when it shares the cores with other busy
processes (SubprocVecEnv's env workers, the suite's worker pool). torch's default, one
thread per core in every process, makes the processes' threads spin against each other:
on 2 cores, PPO with 2 SubprocVecEnv workers ran 1.2-1.7x slower than with one learner
thread (bench/train_rate.py, docs/speed.md)."""

from __future__ import annotations

import os


def usable_cores() -> int:
    """The cores this process may run on, or OMP_NUM_THREADS if smaller (a scheduler such as
    Ray Tune sets it to a trial's share of the machine)."""
    try:
        n = len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        n = os.cpu_count() or 1
    omp = os.environ.get("OMP_NUM_THREADS", "")
    return min(n, int(omp)) if omp.isdigit() and int(omp) > 0 else n


def threads_beside(busy_processes: int) -> int:
    """torch threads for a process beside `busy_processes` others that each keep a core
    busy: the cores they leave, at least 1."""
    return max(1, usable_cores() - busy_processes)


def set_torch_threads(n: int | None) -> int | None:
    """Set torch's intra-op threads to n (None: leave torch's choice as it is); returns the
    count before, to restore it (None if n was None)."""
    if n is None:
        return None
    import torch

    before = torch.get_num_threads()
    torch.set_num_threads(int(n))
    return before
