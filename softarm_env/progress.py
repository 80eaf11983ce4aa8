"""What one episode remembers: how the joint-space distance to the target evolved, for the
observation's progress slots (`observation.progress_memory`), and whether the arm has come
to rest against something (`controller.contact_latch_s`)."""

from __future__ import annotations

import math
from collections import deque


class ProgressMemory:
    """Distances to the target (rad) over the last window_s, and the time (s) since the
    distance last fell by step_rad below its best so far."""

    def __init__(self, dt_s: float, window_s: float = 1.0, step_rad: float = 0.02) -> None:
        if dt_s <= 0 or window_s <= 0 or step_rad <= 0:
            raise ValueError(f"ProgressMemory needs dt_s, window_s, step_rad > 0; got {dt_s}, {window_s}, {step_rad}")
        self.dt_s, self.step_rad = float(dt_s), float(step_rad)
        self._history: deque[float] = deque(maxlen=max(1, round(window_s / dt_s)) + 1)
        self._best_rad, self._since_s = float("inf"), 0.0

    def reset(self, distance_rad: float) -> None:
        self._history.clear()
        self._history.append(float(distance_rad))
        self._best_rad, self._since_s = float(distance_rad), 0.0

    def update(self, distance_rad: float) -> None:
        """One control step later, the distance is distance_rad."""
        self._history.append(float(distance_rad))
        if distance_rad <= self._best_rad - self.step_rad:
            self._best_rad, self._since_s = float(distance_rad), 0.0
        else:
            self._since_s += self.dt_s

    def readings(self) -> dict[str, float]:
        """The observation's progress readings (softarm_env.observation.Readings fields)."""
        return {
            "distance_to_target_rad": self.distance_rad,
            "progress_1s_rad": self.progress_rad,
            "time_since_progress_s": self.time_since_progress_s,
        }

    @property
    def distance_rad(self) -> float:
        return self._history[-1]

    @property
    def progress_rad(self) -> float:
        """How much the distance fell over the window (the oldest kept distance less the present)."""
        return self._history[0] - self._history[-1]

    @property
    def time_since_progress_s(self) -> float:
        return self._since_s


class ContactLatch:
    """Latches once the arm has been in contact for at least latch_s (s) without a break,
    counted in whole control steps of dt_s (ceil(latch_s / dt_s), to rounding; latch_s 0:
    never latches)."""

    def __init__(self, latch_s: float, dt_s: float) -> None:
        if not (math.isfinite(latch_s) and latch_s >= 0) or not (math.isfinite(dt_s) and dt_s > 0):
            raise ValueError(f"ContactLatch needs a finite latch_s >= 0 and dt_s > 0; got {latch_s}, {dt_s}")
        self.latch_steps = max(1, math.ceil(latch_s / dt_s - 1e-9)) if latch_s > 0 else 0
        self.reset()

    def reset(self) -> None:
        self._run, self.latched = 0, False

    def update(self, in_contact: bool) -> None:
        """One control step later; in_contact: whether the arm touched anything during it."""
        self._run = self._run + 1 if in_contact else 0
        if self.latch_steps and self._run >= self.latch_steps:
            self.latched = True
