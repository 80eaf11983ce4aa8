"""People placed around the arm where the arm hides them from a camera, and the recall and
precision of the env's own depth C-obstacle against pybullet's closest-point truth.

Used by tests/test_occlusion.py (recall >= 0.99) and bench/occlusion.py (the table in the
README). Each pose puts the arm at q_rad and one primitive body at a clearance from an
anchor on the arm, along a direction (away from a camera: behind the arm as that camera
sees it; or below; or sideways). The env's camera pipeline (noise and dropout on) renders
the scene with the arm in place.
"""

from __future__ import annotations

from dataclasses import dataclass

import gymnasium as gym
import numpy as np

import softarm_env  # noqa: F401
from softarm_env.robot import ArmKinematics
from softarm_env.sim import Primitive
from softarm_env.world.ground_truth import geometric_distance

SKIN = (0.95, 0.75, 0.6, 1.0)
HAND = Primitive("capsule", radius_m=0.04, length_m=0.10)
FOREARM = Primitive("capsule", radius_m=0.04, length_m=0.26)
TORSO = Primitive("box", half_extents_m=(0.12, 0.2, 0.3))
HEAD = Primitive("sphere", radius_m=0.10)
FINGER = Primitive("capsule", radius_m=0.012, length_m=0.06)  # small enough to hide behind a link


@dataclass(frozen=True)
class Pose:
    name: str
    q_rad: tuple[float, float, float]
    primitive: Primitive
    anchor: str  # "upper_arm", "elbow", "forearm", "tip": a point on the arm
    direction: str  # "behind_cam0", "behind_cam1", "below", "side"
    clearance_m: float  # gap between the arm's surface and the body (0 = touching)


DEFAULT_CAMERAS = ({}, {"position_m": [1.2, 1.5, 1.3]})  # the default pair, as config entries
DEFAULT_CAMERA_POSITIONS_M = tuple(c.position_m for c in softarm_env.EnvConfig().perception.cameras)
Q_REACH = (0.0, 0.3, 0.3)
Q_LOW = (0.4, 0.1, 0.6)
# a finger (2.4 cm across) is smaller than a 64x48 pixel at the arm (about 4 cm at 2 m):
# below what the cameras can resolve; reported, not required (see README)
SMALL_POSES = (
    Pose("finger behind forearm (cam 0), touching", Q_REACH, FINGER, "forearm", "behind_cam0", 0.0),
    Pose("finger behind forearm (cam 0), in the margin", Q_REACH, FINGER, "forearm", "behind_cam0", 0.03),
    Pose("finger behind upper arm (cam 1), touching", Q_REACH, FINGER, "upper_arm", "behind_cam1", 0.0),
    Pose("finger behind forearm (cam 1), in the margin", Q_LOW, FINGER, "forearm", "behind_cam1", 0.02),
)
POSES = (
    Pose("hand behind forearm (cam 0), touching", Q_REACH, HAND, "forearm", "behind_cam0", 0.0),
    Pose("hand behind forearm (cam 0), in the margin", Q_REACH, HAND, "forearm", "behind_cam0", 0.03),
    Pose("hand behind upper arm (cam 1), touching", Q_REACH, HAND, "upper_arm", "behind_cam1", 0.0),
    Pose("hand behind tip (cam 1), in the margin", Q_LOW, HAND, "tip", "behind_cam1", 0.02),
    Pose("hand under the forearm", Q_REACH, HAND, "forearm", "below", 0.01),
    Pose("forearm under the elbow", Q_LOW, FOREARM, "elbow", "below", 0.0),
    Pose("torso near the elbow", Q_REACH, TORSO, "elbow", "side", 0.02),
    Pose("head behind the tip (cam 0)", Q_LOW, HEAD, "tip", "behind_cam0", 0.01),
    Pose("torso behind the arm (cam 0)", Q_LOW, TORSO, "forearm", "behind_cam0", 0.04),
)


def _anchor(kin: ArmKinematics, q: np.ndarray, anchor: str) -> np.ndarray:
    p = kin.points(q)
    return {
        "upper_arm": 0.5 * (p["shoulder"] + p["elbow"]),
        "elbow": p["elbow"],
        "forearm": 0.5 * (p["elbow"] + p["tip"]),
        "tip": p["tip"],
    }[anchor]


def _direction(env, anchor_m: np.ndarray, direction: str) -> np.ndarray:
    if direction.startswith("behind_cam"):
        d = anchor_m - np.asarray(DEFAULT_CAMERA_POSITIONS_M[int(direction[-1])])
    else:
        d = {"below": np.array([0.0, 0.0, -1.0]), "side": np.array([0.0, -1.0, 0.0])}[direction]
    return d / np.linalg.norm(d)


def place(env, pose: Pose) -> int:
    """Create the pose's body in the env's world at its clearance from the arm (bisection on
    pybullet's closest distance); returns its body id. The arm must be at pose.q_rad."""
    base = env.unwrapped
    sim, arm = base.sim, base.robot.body
    anchor = _anchor(base.robot.kinematics, np.asarray(pose.q_rad), pose.anchor)
    d = _direction(env, anchor, pose.direction)
    body = sim.create_static_body(pose.primitive, anchor + 2.0 * d, SKIN, 1e4, 10.0, 0.5)
    lo, hi = 0.0, 2.0
    for _ in range(40):  # the body moves along d until its gap to the arm is the clearance
        mid = 0.5 * (lo + hi)
        sim.set_base_pose(body, (anchor + mid * d).tolist(), [0.0, 0.0, 0.0, 1.0])
        gap = min(sim.closest_distance_m(arm.body_id, link, body, 1.0) for link in (1, 2))
        lo, hi = (mid, hi) if gap < pose.clearance_m else (lo, mid)
    sim.set_base_pose(body, (anchor + hi * d).tolist(), [0.0, 0.0, 0.0, 1.0])
    return body


def make_env(cameras: list | None = None, **perception):
    """The default env (noise, dropout, two cameras unless `cameras`: config entries of
    perception.cameras), nobody scripted."""
    cfg = {"perception": {**perception, **({"cameras": list(cameras)} if cameras is not None else {})}}
    return gym.make("SoftArmHRC-v0", config=cfg)


def camera_setups(width_px: int = 64, height_px: int = 48) -> dict[str, list[dict]]:
    """Each default camera alone, and the pair."""
    cams = [{**c, "width_px": width_px, "height_px": height_px} for c in DEFAULT_CAMERAS]
    return {"cam 0 alone": cams[:1], "cam 1 alone": cams[1:], "both (fused)": cams}


@dataclass
class Counts:
    true: int = 0
    found: int = 0
    claimed: int = 0

    @property
    def recall(self) -> float:
        return self.found / max(self.true, 1)

    @property
    def precision(self) -> float:
        return self.found / max(self.claimed, 1)


def measure(env, poses=POSES, seeds=(0, 1)) -> Counts:
    """Recall and precision of the env's (fused) C-obstacle over all grid cells, summed
    over poses and camera noise seeds."""
    base = env.unwrapped
    pipeline, grid = base.perception, base.perception.grid
    cells = grid.cells()
    margin = base.config.perception.margin_m
    c = Counts()
    for pose in poses:
        env.reset(seed=0, options=None)
        base.robot.reset(np.asarray(pose.q_rad, float))
        body = place(env, pose)
        truth = geometric_distance(base.robot.body, [body], cells, margin + 1e-3) <= margin
        for seed in seeds:
            pipeline.reset(np.random.default_rng(seed))
            pipeline.maybe_capture(0.0, [body], base.robot.body.body_id, base.robot.q)
            found = pipeline.cobstacle.full_map()
            c.true += int(truth.sum())
            c.found += int((found & truth).sum())
            c.claimed += int(found.sum())
        base.sim.client.removeBody(body)
    return c


# hands passing behind the arm through its shadow (bench/occlusion.py, tests/test_occlusion.py)
MOVING_POSES = (POSES[0], POSES[2], POSES[3])  # behind the forearm (cam 0), the upper arm and the tip (cam 1)
MOVING_TRAVEL_M = 0.3  # the hand passes from this far on one side of its pose to as far on the other


@dataclass
class MovingCounts:
    """Recall of the C-obstacle in use against the truth at three times: the frame's capture
    (frame time), its delivery (frame time + latency: when the controller starts using it),
    and the next delivery (the last moment it is used)."""

    frame: Counts
    delivery: Counts
    end_of_use: Counts


def measure_moving(env, pose: Pose, speed_m_per_s: float, seed: int = 0, times: tuple[str, ...] = ("frame",)) -> MovingCounts:
    """A hand passes behind the arm (held at pose.q_rad) through pose's place at
    speed_m_per_s, sideways to the direction it is hidden along; the env's pipeline takes
    every camera frame (noise, dropout, latency, memory). `times`: which truths to compute
    ("frame", "delivery", "end_of_use"; each costs a closest-point check of every cell)."""
    base = env.unwrapped
    pipeline, grid, sim = base.perception, base.perception.grid, base.sim
    cells, margin = grid.cells(), base.config.perception.margin_m
    env.reset(seed=0, options=None)
    base.robot.reset(np.asarray(pose.q_rad, float))
    body = place(env, pose)
    centre = np.asarray(sim.client.getBasePositionAndOrientation(body)[0])
    d = _direction(env, _anchor(base.robot.kinematics, np.asarray(pose.q_rad), pose.anchor), pose.direction)
    side = np.cross(d, [0.0, 0.0, 1.0])
    side /= np.linalg.norm(side)
    duration = 2.0 * MOVING_TRAVEL_M / speed_m_per_s

    def at(t: float) -> np.ndarray:
        return centre + side * (MOVING_TRAVEL_M - speed_m_per_s * min(max(t, 0.0), duration))

    memo: dict[float, np.ndarray] = {}  # one frame's delivery is the next one's capture

    def truth(t: float) -> np.ndarray:
        key = round(t, 9)
        if key not in memo:
            sim.set_base_pose(body, at(t).tolist(), [0.0, 0.0, 0.0, 1.0])
            memo[key] = geometric_distance(base.robot.body, [body], cells, margin + 1e-3) <= margin
        return memo[key]

    period = pipeline.frame_period_s[0]
    out = MovingCounts(Counts(), Counts(), Counts())
    pipeline.reset(np.random.default_rng(seed))
    for k in range(int(np.ceil(duration / period)) + 3):
        t = k * period
        sim.set_base_pose(body, at(t).tolist(), [0.0, 0.0, 0.0, 1.0])
        pipeline.maybe_capture(t, [body], base.robot.body.body_id, base.robot.q)
        found = pipeline.cobstacle.full_map()
        t_frame = pipeline.frame_time_s
        for name, when in (("frame", t_frame), ("delivery", t), ("end_of_use", t + period)):
            if name in times:
                true = truth(when)
                c = getattr(out, name)
                c.true += int(true.sum())
                c.found += int((found & true).sum())
                c.claimed += int(found.sum())
    base.sim.client.removeBody(body)
    return out
