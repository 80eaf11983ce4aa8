"""Scripted, seeded motions of people (pure numpy) and their scenario data classes.

A motion maps time t (s) to a displacement (3,) in metres of the moving point (the
person's wrist, or the whole person) from its start.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from pydantic import Field

from ..config import Coord, Settings, Vec3
from ..names import BodyPartName, MotionKind, MotionMover


class MotionConfig(Settings):
    kind: MotionKind = "static"
    moves: MotionMover = "hand"
    end_m: Vec3 = (0.0, 0.0, 0.0)
    speed_m_per_s: float = Field(0.5, ge=0.0, le=10.0)
    start_delay_s: float = Field(0.0, ge=0.0, le=3600.0)
    hold_s: float = Field(1.0, ge=0.0, le=3600.0)
    n_waypoints: int = Field(5, ge=1, le=1000)
    box_low_m: Vec3 = (0.0, -0.5, 0.2)
    box_high_m: Vec3 = (0.6, 0.5, 0.8)


class PersonConfig(Settings):
    parts: tuple[BodyPartName, ...] = ("hand", "forearm")
    shoulder_m: Vec3 = (0.4, -0.8, 0.6)
    wrist_m: Vec3 = (0.4, -0.4, 0.45)
    motion: MotionConfig = MotionConfig()


class FixedBodyConfig(Settings):
    """A static box (table, wall) in the workspace."""

    position_m: Vec3 = (0.5, 0.0, 0.1)
    half_extents_m: tuple[Coord, Coord, Coord] = (0.1, 0.1, 0.1)
    contact_stiffness_n_per_m: float = Field(75e3, ge=1.0, le=1e9)
    contact_damping_ns_per_m: float = Field(100.0, ge=0.0, le=1e7)


class ScenarioConfig(Settings):
    people: tuple[PersonConfig, ...] = ()
    fixed_bodies: tuple[FixedBodyConfig, ...] = ()


PathMaker = Callable[[np.ndarray, np.ndarray, MotionConfig, np.random.Generator], np.ndarray]
# motion kind -> the waypoints (K, 3) of its path, from the start and end points (m)
_PATHS: dict[str, PathMaker] = {
    "static": lambda start, end, cfg, rng: start[None, :],
    "approach": lambda start, end, cfg, rng: np.vstack([start, end]),
    "pass_through": lambda start, end, cfg, rng: np.vstack([start, end]),
    "reach_and_retreat": lambda start, end, cfg, rng: np.vstack([start, end, end, start]),
    "random_waypoints": lambda start, end, cfg, rng: np.vstack(
        [start, rng.uniform(cfg.box_low_m, cfg.box_high_m, size=(cfg.n_waypoints, 3))]
    ),
}


class MotionScript:
    """Position of the moving point over time for one person (seeded at reset)."""

    def __init__(self, cfg: MotionConfig, start_m: np.ndarray, rng: np.random.Generator) -> None:
        self.cfg = cfg
        self.start = np.asarray(start_m, float)
        self.path = _PATHS[cfg.kind](self.start, np.asarray(cfg.end_m, float), cfg, rng)
        seg = np.linalg.norm(np.diff(self.path, axis=0), axis=1)
        speed = max(cfg.speed_m_per_s, 1e-9)
        durations = seg / speed
        if cfg.kind == "reach_and_retreat":
            durations[1] = cfg.hold_s
        self.knots_s = np.concatenate([[0.0], np.cumsum(durations)])
        self.moving = cfg.kind != "static" and cfg.speed_m_per_s > 0

    def positions(self, times_s: np.ndarray) -> np.ndarray:
        """Moving point (T, 3) in m at times (T,) in s."""
        t = np.asarray(times_s, float) - self.cfg.start_delay_s
        if not self.moving:
            return np.repeat(self.path[:1], len(t), axis=0)
        tc = np.clip(t, 0.0, self.knots_s[-1])
        out = np.stack([np.interp(tc, self.knots_s, self.path[:, j]) for j in range(3)], axis=-1)
        if self.cfg.kind == "pass_through":
            direction = self.path[-1] - self.path[0]
            direction = direction / max(np.linalg.norm(direction), 1e-12)
            beyond = np.maximum(t - self.knots_s[-1], 0.0)
            out = out + beyond[:, None] * self.cfg.speed_m_per_s * direction
        return out

    def advancing(self, t_s: float) -> bool:
        """Whether the person is moving forward along the script at motion time t_s (s):
        after the start delay and before the end (a whole path; for reach_and_retreat the
        reach only, not the hold or the way back; pass_through and random waypoints walk on)."""
        t = t_s - self.cfg.start_delay_s
        if not self.moving or t < 0.0:
            return False
        if self.cfg.kind == "pass_through":
            return True
        end = self.knots_s[1] if self.cfg.kind == "reach_and_retreat" else self.knots_s[-1]
        return t < end

    def position(self, t_s: float) -> np.ndarray:
        """Moving point (3,) at time t_s (m)."""
        return self.positions(np.array([t_s]))[0]
