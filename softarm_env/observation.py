"""The observation spec: ONE list of slots, from which the Box, `obs_slices` and the
README's table all come.

A slot has a name (with its unit), a width, a meaning, its bounds (from the config) and how
to read it (from the env's `Readings` of the present step). Values are clipped to the
bounds; +inf distances (nothing seen) read as the camera range.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from gymnasium import spaces

from .config import EnvConfig
from .names import N_ACTIONS, N_JOINTS


@dataclass(frozen=True)
class Readings:
    """What the observation is made of at one step (float64, SI units)."""

    q_rad: np.ndarray
    qdot_rad_per_s: np.ndarray
    stiffness_fraction: np.ndarray
    target_rad: np.ndarray
    d_min_m: float
    cartesian_distance_m: float
    cforce_nm: np.ndarray
    base_action: np.ndarray
    # progress memory (observation.progress_memory): present distance to the target (rad),
    # how much it fell over the last second (rad), time since it last fell by PROGRESS_STEP_RAD (s)
    distance_to_target_rad: float = 0.0
    progress_1s_rad: float = 0.0
    time_since_progress_s: float = 0.0
    # observation.seen_person_distance: distance (m) from the arm to the seen people's surfaces
    seen_person_distance_m: float = np.inf
    # a joint action_interface: the target (3,) rad the arm's PD tracks
    joint_target_rad: np.ndarray | None = None
    # observation.felt_torque: the external joint torque (3,) N*m the arm's contact sensing felt
    felt_torque_nm: np.ndarray | None = None


@dataclass(frozen=True)
class BoundsContext:
    """Numbers the slot bounds depend on."""

    lower_limit_rad: np.ndarray
    upper_limit_rad: np.ndarray
    max_range_m: float
    cfg: EnvConfig


Bounds = Callable[[BoundsContext], tuple[np.ndarray, np.ndarray]]


@dataclass(frozen=True)
class Slot:
    name: str
    width: int
    meaning: str
    bounds: Bounds
    read: Callable[[Readings], np.ndarray | float]


def _box(lo: float, hi: float, width: int) -> tuple[np.ndarray, np.ndarray]:
    return np.full(width, lo), np.full(width, hi)


SLOTS: tuple[Slot, ...] = (
    Slot(
        "joint_angle_rad",
        N_JOINTS,
        "joint angles q, rad",
        lambda c: (
            c.lower_limit_rad - c.cfg.observation.joint_angle_slack_rad,
            c.upper_limit_rad + c.cfg.observation.joint_angle_slack_rad,
        ),
        lambda r: r.q_rad,
    ),
    Slot(
        "joint_speed_rad_per_s",
        N_JOINTS,
        "joint speeds, rad/s",
        lambda c: _box(-c.cfg.sim.blowup_joint_speed_rad_per_s, c.cfg.sim.blowup_joint_speed_rad_per_s, N_JOINTS),
        lambda r: r.qdot_rad_per_s,
    ),
    Slot(
        "stiffness_fraction",
        N_JOINTS,
        "joint stiffness, fraction of the maximum",
        lambda c: _box(0.0, 1.0, N_JOINTS),
        lambda r: r.stiffness_fraction,
    ),
    Slot(
        "target_angle_rad",
        N_JOINTS,
        "target configuration, rad",
        lambda c: (c.lower_limit_rad, c.upper_limit_rad),
        lambda r: r.target_rad,
    ),
    Slot(
        "d_min_m",
        1,
        "depth-space distance estimate at q's grid cell, m (max range = nothing seen)",
        lambda c: _box(-c.max_range_m, c.max_range_m, 1),
        lambda r: r.d_min_m,
    ),
    Slot(
        "cartesian_distance_m",
        1,
        "back-projected arm-to-person distance estimate, m",
        lambda c: _box(0.0, c.max_range_m, 1),
        lambda r: r.cartesian_distance_m,
    ),
    Slot(
        "cforce_nm",
        N_JOINTS,
        "the baseline's C-force F_R per joint, N·m",
        lambda c: _box(-c.cfg.observation.cforce_limit_nm, c.cfg.observation.cforce_limit_nm, N_JOINTS),
        lambda r: r.cforce_nm,
    ),
    Slot(
        "base_action",
        N_ACTIONS,
        "the baseline's command in normalised command units",
        lambda c: _box(-1.0, 1.0, N_ACTIONS),
        lambda r: r.base_action,
    ),
)


# the distance to the target must fall by this much (rad) to count as progress
PROGRESS_STEP_RAD = 0.02

# appended with observation.progress_memory: a stuck arm looks like a moving one to a
# memoryless policy
PROGRESS_SLOTS: tuple[Slot, ...] = (
    Slot(
        "distance_to_target_rad",
        1,
        "joint-space distance to the target, rad",
        lambda c: _box(0.0, 10.0, 1),
        lambda r: r.distance_to_target_rad,
    ),
    Slot(
        "progress_1s_rad",
        1,
        "how much the distance to the target fell over the last second, rad",
        lambda c: _box(-10.0, 10.0, 1),
        lambda r: r.progress_1s_rad,
    ),
    Slot(
        "time_since_progress_s",
        1,
        f"time since the distance to the target last fell by {PROGRESS_STEP_RAD} rad, s",
        lambda c: _box(0.0, c.cfg.task.time_limit_s, 1),
        lambda r: r.time_since_progress_s,
    ),
)


# appended last with observation.seen_person_distance: tells a seen person from unseen space
SEEN_PERSON_SLOT = Slot(
    "seen_person_distance_m",
    1,
    "distance from the arm to the people's surfaces the cameras see (no unseen space), m "
    "(clipped to observation.seen_person_distance_max_m if > 0)",
    lambda c: _box(0.0, c.cfg.observation.seen_person_distance_max_m or c.max_range_m, 1),
    lambda r: r.seen_person_distance_m,
)


# appended last with action_interface "joint_delta": the increments' sum is state the policy must see
JOINT_TARGET_SLOT = Slot(
    "joint_target_rad",
    N_JOINTS,
    "the joint-position target the arm's PD tracks (the increments' sum), rad",
    lambda c: (c.lower_limit_rad, c.upper_limit_rad),
    lambda r: r.joint_target_rad,
)


# appended last with observation.target_error: the error a learner acts on, given directly, so
# that a policy near the target need not cancel two large slots (q, target) to a centimetre
TARGET_ERROR_SLOT = Slot(
    "target_error_rad",
    N_JOINTS,
    "target minus joint angles, rad",
    # the joint span (q may overshoot a limit a little: a clip there would need the target at
    # the opposite limit; the bounds stay those the 2026-12-24 runs' models were trained with)
    lambda c: (c.lower_limit_rad - c.upper_limit_rad, c.upper_limit_rad - c.lower_limit_rad),
    lambda r: r.target_rad - r.q_rad,
)


# appended last with observation.tracked_target_error (a joint interface): what the increments
# have still to add, given directly (otherwise a sum of three slots: error, q, tracked target)
TRACKED_TARGET_ERROR_SLOT = Slot(
    "tracked_target_error_rad",
    N_JOINTS,
    "the task's target minus the target the arm's PD tracks, rad "
    "(clipped to +-observation.tracked_target_error_max_rad if > 0)",
    lambda c: _symmetric(c.cfg.observation.tracked_target_error_max_rad or c.upper_limit_rad - c.lower_limit_rad),
    lambda r: r.target_rad - r.joint_target_rad,
)


def _symmetric(half_width: np.ndarray | float) -> tuple[np.ndarray, np.ndarray]:
    width = np.broadcast_to(np.asarray(half_width, float), (N_JOINTS,))
    return -width, width.copy()


# appended last with observation.felt_torque: contact as the arm feels it (with the observer,
# from its own signals), so that a policy can tell pressing on someone from being stuck
FELT_TORQUE_SLOT = Slot(
    "felt_torque_nm",
    N_JOINTS,
    "the external joint torque the arm feels (controller.external_torque: the momentum observer "
    "or the simulator's contact forces), N*m, clipped to +-observation.felt_torque_max_nm",
    lambda c: _symmetric(c.cfg.observation.felt_torque_max_nm),
    lambda r: r.felt_torque_nm,
)


def slots_for(cfg: EnvConfig) -> tuple[Slot, ...]:
    """The observation's slots under this config."""
    slots = SLOTS + PROGRESS_SLOTS if cfg.observation.progress_memory else SLOTS
    slots = slots + (SEEN_PERSON_SLOT,) if cfg.observation.seen_person_distance else slots
    slots = slots + (JOINT_TARGET_SLOT,) if cfg.controller.action_interface == "joint_delta" else slots
    slots = slots + (TARGET_ERROR_SLOT,) if cfg.observation.target_error else slots
    slots = slots + (TRACKED_TARGET_ERROR_SLOT,) if cfg.observation.tracked_target_error else slots
    return slots + (FELT_TORQUE_SLOT,) if cfg.observation.felt_torque else slots


def obs_slices(slots: tuple[Slot, ...] = SLOTS) -> dict[str, slice]:
    """name -> slice of the flat observation."""
    out, start = {}, 0
    for slot in slots:
        out[slot.name] = slice(start, start + slot.width)
        start += slot.width
    return out


class ObservationSpec:
    """The flat state observation: its Box and its assembly from `Readings`."""

    def __init__(self, context: BoundsContext, slots: tuple[Slot, ...] = SLOTS) -> None:
        self.slots = slots
        self.slices = obs_slices(slots)
        self._slice_list = [self.slices[slot.name] for slot in slots]
        self.max_range_m = context.max_range_m
        bounds = [slot.bounds(context) for slot in slots]
        self.low = np.concatenate([lo for lo, _ in bounds]).astype(np.float32)
        self.high = np.concatenate([hi for _, hi in bounds]).astype(np.float32)
        self.space = spaces.Box(self.low, self.high, dtype=np.float32)

    def assemble(self, readings: Readings) -> np.ndarray:
        """The observation (float32) for these readings, clipped to the bounds."""
        obs = np.empty(self.low.shape[0])
        for slot, where in zip(self.slots, self._slice_list):
            obs[where] = np.ravel(slot.read(readings))
        if not np.isfinite(obs).all():
            obs = np.nan_to_num(obs, posinf=self.max_range_m, neginf=-self.max_range_m)
        return np.clip(obs, self.low, self.high).astype(np.float32)


def camera_range_m(cfg: EnvConfig) -> float:
    """The longest camera range (m): what the distance slots read when nothing is seen."""
    return max((c.max_range_m for c in cfg.perception.cameras), default=4.0)


def observation_spec(cfg: EnvConfig) -> ObservationSpec:
    """The flat state observation an EnvConfig's env gives (its slots and bounds)."""
    lower = np.array([j.lower_limit_rad for j in cfg.arm.joints])
    upper = np.array([j.upper_limit_rad for j in cfg.arm.joints])
    return ObservationSpec(BoundsContext(lower, upper, camera_range_m(cfg), cfg), slots_for(cfg))


def observation_space(spec: ObservationSpec, cfg: EnvConfig, has_perception: bool, max_range_m: float) -> spaces.Space:
    """The state Box, or with observation.include_depth_image a Dict of it ("state") and
    camera 0's depth image ("depth", (1, H, W) in m)."""
    if not cfg.observation.include_depth_image:
        return spec.space
    if not has_perception:
        raise ValueError("observation.include_depth_image needs perception.enabled: true")
    cam = cfg.perception.cameras[0]
    depth = spaces.Box(0.0, max_range_m, shape=(1, cam.height_px, cam.width_px), dtype=np.float32)
    return spaces.Dict({"state": spec.space, "depth": depth})


def markdown_table(slots: tuple[Slot, ...] = SLOTS) -> str:
    """The README's observation table."""
    lines = ["| index | name | meaning |", "|---|---|---|"]
    for slot in slots:
        s = obs_slices(slots)[slot.name]
        index = str(s.start) if slot.width == 1 else f"{s.start}–{s.stop - 1}"
        lines.append(f"| {index} | `{slot.name}` | {slot.meaning} |")
    return "\n".join(lines)
