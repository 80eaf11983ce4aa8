"""Compiled pose arithmetic of the people's body parts (numba, cached on disk), with the
numpy definition of what it computes beside it (`person_part_poses_reference`,
`quat_z_to_rows_reference`; tests/test_kernels.py checks one against the other).

An arm is two limbs of fixed lengths, shoulder -> elbow -> wrist. The wrist is placed on
the line from the shoulder towards its target, at the target's distance clamped to what
the limbs can reach; the elbow lies on the circle of points at the limbs' lengths from
both, at the point lowest below the reach line (the arm hangs): offset from that line
along "down less its component along the reach". For a vertical reach no direction is
lower than another; the elbow then points along the person's facing direction (or +x
when no facing is given). Lengths in m.
"""

from __future__ import annotations

import numpy as np

from ..compiled import compiled

# the parts person_part_poses returns, in this order
PART_ORDER = ("upper_arm", "forearm", "hand", "torso", "head")
MIN_LENGTH_M = 1e-9  # a reach shorter than this has no direction: the arm reaches down
VERTICAL_REACH = 1e-3  # |down less its part along the reach| below this: a vertical reach
REACH_SLACK_M = 1e-6  # the wrist stays this much inside the limbs' reach (and outside their overlap)


@compiled
def _norm3(x: float, y: float, z: float) -> float:
    return np.sqrt(x * x + y * y + z * z)


@compiled
def _quat_z_to(dx: float, dy: float, dz: float, out: np.ndarray) -> None:
    """out (4,) = quaternion (x, y, z, w) turning the local z axis onto direction d (the
    half-turn about x for d = -z)."""
    n = max(_norm3(dx, dy, dz), 1e-12)
    x, y, z = dx / n, dy / n, dz / n
    w = 1.0 + z
    if w < 1e-9:
        out[0], out[1], out[2], out[3] = 1.0, 0.0, 0.0, 0.0
        return
    m = np.sqrt(y * y + x * x + w * w)
    out[0], out[1], out[2], out[3] = -y / m, x / m, 0.0, w / m


@compiled
def quat_z_to_rows(directions: np.ndarray) -> np.ndarray:
    """Quaternions (N, 4) turning the local z axis onto each direction (N, 3)."""
    out = np.empty((directions.shape[0], 4))
    for i in range(directions.shape[0]):
        _quat_z_to(directions[i, 0], directions[i, 1], directions[i, 2], out[i])
    return out


@compiled
def _arm_chain(
    shoulder: np.ndarray,
    wrist: np.ndarray,
    facing_x: float,
    facing_y: float,
    upper_arm_m: float,
    forearm_m: float,
    elbow_out: np.ndarray,
    wrist_out: np.ndarray,
) -> None:
    """Elbow and wrist (3,) of an arm reaching from shoulder towards wrist (3,): see the
    module's docstring; (facing_x, facing_y) the horizontal facing direction."""
    v0, v1, v2 = wrist[0] - shoulder[0], wrist[1] - shoulder[1], wrist[2] - shoulder[2]
    dist = _norm3(v0, v1, v2)
    if dist < MIN_LENGTH_M:
        u0, u1, u2 = 0.0, 0.0, -1.0
    else:
        u0, u1, u2 = v0 / dist, v1 / dist, v2 / dist
    dist = min(max(dist, abs(upper_arm_m - forearm_m) + REACH_SLACK_M), upper_arm_m + forearm_m - REACH_SLACK_M)
    a = (upper_arm_m * upper_arm_m - forearm_m * forearm_m + dist * dist) / (2.0 * dist)
    h = np.sqrt(max(upper_arm_m * upper_arm_m - a * a, 0.0))
    # down (0, 0, -1) less its component along u: (0, 0, -1) + u_z u
    d0, d1, d2 = u2 * u0, u2 * u1, -1.0 + u2 * u2
    n = _norm3(d0, d1, d2)
    if n < VERTICAL_REACH:  # the facing direction (or +x) less its component along u
        r0, r1 = (facing_x, facing_y) if facing_x * facing_x + facing_y * facing_y > 0.25 else (1.0, 0.0)
        along = r0 * u0 + r1 * u1
        d0, d1, d2 = r0 - along * u0, r1 - along * u1, -along * u2
        n = _norm3(d0, d1, d2)
    d0, d1, d2 = d0 / n, d1 / n, d2 / n
    elbow_out[0] = shoulder[0] + a * u0 + h * d0
    elbow_out[1] = shoulder[1] + a * u1 + h * d1
    elbow_out[2] = shoulder[2] + a * u2 + h * d2
    wrist_out[0], wrist_out[1], wrist_out[2] = shoulder[0] + dist * u0, shoulder[1] + dist * u1, shoulder[2] + dist * u2


@compiled
def person_part_poses(
    shoulder: np.ndarray,
    wrist: np.ndarray,
    upper_arm_m: float,
    forearm_m: float,
    hand_len_m: float,
    below_m: float,
    sideways_m: float,
    behind_m: float,
    head_above_m: float,
) -> tuple[np.ndarray, np.ndarray]:
    """Positions (T, 5, 3) and quaternions (T, 5, 4) of PART_ORDER at T times, from the
    shoulder and the wrist target (T, 3); lengths and layout offsets in m. The person faces
    the world's z axis horizontally (facing = -shoulder_xy / |shoulder_xy|; zero at the
    axis), the torso turned to face it. The hand's centre lies half of hand_len_m beyond the
    wrist along the forearm; the torso below the shoulder, beside it and behind it
    (facing); the head above the torso."""
    n = shoulder.shape[0]
    pos, quat = np.empty((n, 5, 3)), np.empty((n, 5, 4))
    elbow, reached = np.empty(3), np.empty(3)
    for t in range(n):
        s = shoulder[t]
        r = max(np.sqrt(s[0] * s[0] + s[1] * s[1]), MIN_LENGTH_M)
        a0, a1 = -s[0] / r, -s[1] / r
        half_yaw = 0.5 * np.arctan2(a1, a0)
        _arm_chain(s, wrist[t], a0, a1, upper_arm_m, forearm_m, elbow, reached)
        f0, f1, f2 = reached[0] - elbow[0], reached[1] - elbow[1], reached[2] - elbow[2]
        m = max(_norm3(f0, f1, f2), 1e-12)
        f0, f1, f2 = f0 / m, f1 / m, f2 / m
        half = 0.5 * hand_len_m
        for k in range(3):
            pos[t, 0, k] = 0.5 * (s[k] + elbow[k])
            pos[t, 1, k] = 0.5 * (elbow[k] + reached[k])
        pos[t, 2, 0], pos[t, 2, 1], pos[t, 2, 2] = reached[0] + half * f0, reached[1] + half * f1, reached[2] + half * f2
        _quat_z_to(elbow[0] - s[0], elbow[1] - s[1], elbow[2] - s[2], quat[t, 0])
        _quat_z_to(f0, f1, f2, quat[t, 1])
        _quat_z_to(f0, f1, f2, quat[t, 2])
        # torso: below the shoulder, beside it (side = (-a1, a0, 0)) and behind it (facing)
        pos[t, 3, 0] = s[0] + sideways_m * a1 - behind_m * a0
        pos[t, 3, 1] = s[1] - sideways_m * a0 - behind_m * a1
        pos[t, 3, 2] = s[2] - below_m
        pos[t, 4, 0], pos[t, 4, 1], pos[t, 4, 2] = pos[t, 3, 0], pos[t, 3, 1], pos[t, 3, 2] + head_above_m
        quat[t, 3, 0], quat[t, 3, 1], quat[t, 3, 2], quat[t, 3, 3] = 0.0, 0.0, np.sin(half_yaw), np.cos(half_yaw)
        quat[t, 4, 0], quat[t, 4, 1], quat[t, 4, 2], quat[t, 4, 3] = 0.0, 0.0, 0.0, 1.0
    return pos, quat


# ---------------------------------------------------------------- numpy references


def _unit_rows(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def quat_z_to_rows_reference(directions: np.ndarray) -> np.ndarray:
    """numpy definition of quat_z_to_rows: the shortest-arc rotation from z onto each
    direction, (-d_y, d_x, 0, 1 + d_z) normalised, the half-turn about x for -z."""
    d = directions / np.maximum(np.linalg.norm(directions, axis=1, keepdims=True), 1e-12)
    q = np.stack([-d[:, 1], d[:, 0], np.zeros(len(d)), 1.0 + d[:, 2]], axis=1)
    flipped = q[:, 3] < 1e-9
    q[flipped] = [1.0, 0.0, 0.0, 0.0]
    return _unit_rows(q)


def arm_chain_reference(
    shoulder: np.ndarray, wrist: np.ndarray, facing: np.ndarray, upper_arm_m: float, forearm_m: float
) -> tuple[np.ndarray, np.ndarray]:
    """numpy definition of the elbow and wrist (T, 3) of person_part_poses."""
    v = wrist - shoulder
    dist = np.linalg.norm(v, axis=1)
    u = np.where((dist < MIN_LENGTH_M)[:, None], [0.0, 0.0, -1.0], v / np.maximum(dist, MIN_LENGTH_M)[:, None])
    dist = np.clip(dist, abs(upper_arm_m - forearm_m) + REACH_SLACK_M, upper_arm_m + forearm_m - REACH_SLACK_M)
    a = (upper_arm_m**2 - forearm_m**2 + dist**2) / (2 * dist)
    h = np.sqrt(np.maximum(upper_arm_m**2 - a**2, 0.0))
    down = np.array([0.0, 0.0, -1.0])
    d = down - (u @ down)[:, None] * u
    fallback = np.where((np.sum(facing**2, axis=1) > 0.25)[:, None], np.c_[facing, np.zeros(len(u))], [1.0, 0.0, 0.0])
    fallback = fallback - np.sum(fallback * u, axis=1, keepdims=True) * u
    d = np.where((np.linalg.norm(d, axis=1) < VERTICAL_REACH)[:, None], fallback, d)
    elbow = shoulder + a[:, None] * u + h[:, None] * _unit_rows(d)
    return elbow, shoulder + dist[:, None] * u


def facing_reference(shoulder: np.ndarray) -> np.ndarray:
    """Horizontal facing directions (T, 2) of people with shoulders (T, 3): towards the z axis."""
    return -shoulder[:, :2] / np.maximum(np.linalg.norm(shoulder[:, :2], axis=1, keepdims=True), MIN_LENGTH_M)


def person_part_poses_reference(
    shoulder: np.ndarray,
    wrist: np.ndarray,
    upper_arm_m: float,
    forearm_m: float,
    hand_len_m: float,
    below_m: float,
    sideways_m: float,
    behind_m: float,
    head_above_m: float,
) -> tuple[np.ndarray, np.ndarray]:
    """numpy definition of person_part_poses."""
    facing = facing_reference(shoulder)
    half_yaw = np.arctan2(facing[:, 1], facing[:, 0]) / 2
    elbow, reached = arm_chain_reference(shoulder, wrist, facing, upper_arm_m, forearm_m)
    fore = _unit_rows(reached - elbow)
    zeros = np.zeros(len(shoulder))
    side = np.stack([-facing[:, 1], facing[:, 0], zeros], axis=1)
    behind = np.stack([facing[:, 0], facing[:, 1], zeros], axis=1)
    torso = shoulder - [0.0, 0.0, below_m] - sideways_m * side - behind_m * behind
    pos = np.stack(
        [
            (shoulder + elbow) / 2,
            (elbow + reached) / 2,
            reached + 0.5 * hand_len_m * fore,
            torso,
            torso + [0, 0, head_above_m],
        ],
        axis=1,
    )
    ones = np.ones(len(shoulder))
    quat = np.stack(
        [
            quat_z_to_rows_reference(elbow - shoulder),
            quat_z_to_rows_reference(fore),
            quat_z_to_rows_reference(fore),
            np.stack([zeros, zeros, np.sin(half_yaw), np.cos(half_yaw)], axis=1),
            np.stack([zeros, zeros, zeros, ones], axis=1),
        ],
        axis=1,
    )
    return pos, quat
