"""Point-to-point task in joint space: sampling, success, and the reward terms."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from .config import RewardConfig, TaskConfig
from .robot.kinematics import ArmKinematics

Feasible = Callable[[np.ndarray], np.ndarray]
RESET_OPTIONS = ("start_rad", "target_rad")  # the env's reset(options=...) keys: joint angles (3,) in rad


class PointToPointTask:
    """Start and target drawn inside the joint limits, above the floor, holdable.

    `holdable(q (N, 3)) -> (N,) bool` says whether the actuators can hold q against
    gravity; the env passes the VSA model's answer.
    """

    def __init__(self, cfg: TaskConfig, reward_cfg: RewardConfig, kinematics: ArmKinematics, holdable: Feasible) -> None:
        self.cfg = cfg
        self.reward_cfg = reward_cfg
        self.kin = kinematics
        self.holdable = holdable
        self.low = kinematics.lower_limit_rad + cfg.limit_margin_rad
        self.high = kinematics.upper_limit_rad - cfg.limit_margin_rad
        self.target_rad = np.zeros(3)

    def _valid(self, q: np.ndarray) -> np.ndarray:
        return (self.kin.lowest_point_m(q) >= self.cfg.min_clearance_above_floor_m) & self.holdable(q)

    def sample_configuration(self, rng: np.random.Generator, n: int = 1) -> np.ndarray:
        """n valid configurations (n, 3), drawn uniformly and rejected until valid."""
        out = np.empty((0, 3))
        for _ in range(1000):
            q = rng.uniform(self.low, self.high, size=(max(4 * n, 16), 3))
            out = np.concatenate([out, q[self._valid(q)]])
            if len(out) >= n:
                return out[:n]
        raise RuntimeError("could not sample valid configurations: check joint limits and task.min_clearance_above_floor_m")

    def check_options(self, options: Any) -> dict[str, np.ndarray]:
        """Checked reset options (None or a mapping of RESET_OPTIONS to 3 joint angles in
        rad within the joint limits); ValueError naming the bad key or value."""
        if options is None:
            return {}
        if not isinstance(options, Mapping):
            raise ValueError(f"reset options must be a mapping with keys {list(RESET_OPTIONS)}, got {options!r}")
        unknown = sorted(set(options) - set(RESET_OPTIONS))
        if unknown:
            raise ValueError(f"unknown reset option(s) {unknown}; known: {list(RESET_OPTIONS)}")
        lower, upper, out = self.kin.lower_limit_rad, self.kin.upper_limit_rad, {}
        for key, value in options.items():
            try:
                q = np.array(value, dtype=float)  # a copy: the caller's array is not kept
            except (TypeError, ValueError):
                q = None
            if isinstance(value, (str, bytes, Mapping)) or q is None or q.shape != (3,) or not np.all(np.isfinite(q)):
                raise ValueError(
                    f"reset option {key!r} = {value!r} must be a sequence of 3 finite joint angles in rad "
                    f"(joints 1-3, e.g. [0.0, 0.5, 0.0]), got a {type(value).__name__}"
                )
            if np.any(q < lower) or np.any(q > upper):
                raise ValueError(
                    f"reset option {key} = {q.tolist()} is beyond the joint limits {lower.tolist()} .. {upper.tolist()} rad"
                )
            out[key] = q
        return out

    def sample(
        self, rng: np.random.Generator, start_rad: np.ndarray | None = None, target_rad: np.ndarray | None = None
    ) -> tuple[np.ndarray, np.ndarray]:
        """(start, target), at least min_start_target_distance_rad apart; a start or target
        given here (reset options), else fixed in the config, is used as given."""
        fixed_start = (
            start_rad if start_rad is not None else (np.asarray(self.cfg.start_rad, float) if self.cfg.start_rad else None)
        )
        fixed_target = (
            target_rad if target_rad is not None else (np.asarray(self.cfg.target_rad, float) if self.cfg.target_rad else None)
        )
        if fixed_start is not None and fixed_target is not None:
            self.target_rad = fixed_target
            return fixed_start.copy(), fixed_target.copy()
        for _ in range(1000):
            start, target = self.sample_configuration(rng, 2)
            start = fixed_start.copy() if fixed_start is not None else start
            target = fixed_target.copy() if fixed_target is not None else target
            if np.linalg.norm(target - start) >= self.cfg.min_start_target_distance_rad:
                self.target_rad = target
                return start, target
        raise RuntimeError("could not sample start/target far enough apart: lower task.min_start_target_distance_rad")

    def distance_rad(self, q: np.ndarray) -> float:
        return float(np.linalg.norm(self.target_rad - q))

    def is_success(self, q: np.ndarray, qdot: np.ndarray, in_contact: bool = False) -> bool:
        """Within success_tolerance_rad of the target, slower than success_max_speed_rad_per_s,
        and (task.success_needs_free_arm) not in contact at this control step."""
        if in_contact and self.cfg.success_needs_free_arm:
            return False
        return (
            self.distance_rad(q) <= self.cfg.success_tolerance_rad
            and float(np.linalg.norm(qdot)) <= self.cfg.success_max_speed_rad_per_s
        )

    def reward_terms(
        self, previous_distance_rad: float, distance_rad: float, success: bool, impulse_ns: float, dt_s: float
    ) -> dict[str, float]:
        """Named reward terms of one step of dt_s; the reward is their sum."""
        w = self.reward_cfg
        return {
            "reward_progress": w.progress_weight_per_rad * (previous_distance_rad - distance_rad),
            "reward_success": w.success_bonus if success else 0.0,
            "reward_impact": -w.impulse_weight_per_ns * impulse_ns,
            "reward_time": -w.time_penalty_per_s * dt_s,
        }
