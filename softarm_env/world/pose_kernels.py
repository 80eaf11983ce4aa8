"""Compiled pose arithmetic of the people's body parts (numba, cached on disk).

The operations and their order are those of the numpy expressions they replaced (a
three- or four-term sum over a row is ((x0 + x1) + x2) + x3, as numpy's add.reduce), so the
poses are bit for bit the same. Trigonometry (the torso's yaw) stays in numpy, whose SIMD
sin/cos need not match libm's.
"""

from __future__ import annotations

import numpy as np

from ..compiled import compiled

# the parts person_part_poses returns, in this order
PART_ORDER = ("upper_arm", "forearm", "hand", "torso", "head")


@compiled
def _norm3(x: float, y: float, z: float) -> float:
    return np.sqrt((x * x + y * y) + z * z)


@compiled
def _quat_z_to(dx: float, dy: float, dz: float, out: np.ndarray) -> None:
    """out (4,) = quaternion (x, y, z, w) turning the local z axis onto direction d."""
    n = max(_norm3(dx, dy, dz), 1e-12)
    x, y, z = dx / n, dy / n, dz / n
    w = 1.0 + z
    if w < 1e-9:
        out[0], out[1], out[2], out[3] = 1.0, 0.0, 0.0, 0.0
        return
    m = max(np.sqrt((((-y) * (-y) + x * x) + 0.0 * 0.0) + w * w), 1e-12)
    out[0], out[1], out[2], out[3] = (-y) / m, x / m, 0.0 / m, w / m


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
    upper_arm_m: float,
    forearm_m: float,
    upper_arm_sq_m2: float,
    sq_difference_m2: float,
    elbow_out: np.ndarray,
    wrist_out: np.ndarray,
) -> None:
    """Elbow and wrist (3,) of an arm reaching from shoulder towards wrist (3,), the elbow
    hanging down; a wrist beyond reach is pulled back within reach. The squares come from
    Python (upper_arm**2, upper_arm**2 - forearm**2): Python's ** is libm's pow, numba's is
    x * x, and the two differ in the last bit for about 0.1 % of doubles."""
    v0, v1, v2 = wrist[0] - shoulder[0], wrist[1] - shoulder[1], wrist[2] - shoulder[2]
    dist = _norm3(v0, v1, v2)
    s = max(dist, 1e-9)
    u0, u1, u2 = v0 / s, v1 / s, v2 / s
    dist = min(max(dist, abs(upper_arm_m - forearm_m) + 1e-6), upper_arm_m + forearm_m - 1e-6)
    a = (sq_difference_m2 + dist * dist) / (2 * dist)
    h = np.sqrt(max(upper_arm_sq_m2 - a * a, 0.0))
    d0, d1, d2 = 0.0 - u2 * u0, 0.0 - u2 * u1, -1.0 - u2 * u2  # straight down, less its part along u
    n = _norm3(d0, d1, d2)
    if n > 1e-9:
        m = max(n, 1e-12)
        d0, d1, d2 = d0 / m, d1 / m, d2 / m
    else:
        d0, d1, d2 = 1.0, 0.0, 0.0
    elbow_out[0] = (shoulder[0] + a * u0) + h * d0
    elbow_out[1] = (shoulder[1] + a * u1) + h * d1
    elbow_out[2] = (shoulder[2] + a * u2) + h * d2
    wrist_out[0], wrist_out[1], wrist_out[2] = shoulder[0] + dist * u0, shoulder[1] + dist * u1, shoulder[2] + dist * u2


@compiled
def person_part_poses(
    shoulder: np.ndarray,
    wrist: np.ndarray,
    facing: np.ndarray,
    sin_half_yaw: np.ndarray,
    cos_half_yaw: np.ndarray,
    upper_arm_m: float,
    forearm_m: float,
    upper_arm_sq_m2: float,
    sq_difference_m2: float,
    hand_len_m: float,
    below_m: float,
    sideways_m: float,
    behind_m: float,
    head_above_m: float,
) -> tuple[np.ndarray, np.ndarray]:
    """Positions (T, 5, 3) and quaternions (T, 5, 4) of PART_ORDER at T times, from the
    shoulder and the wrist target (T, 3), the horizontal facing direction (T, 2) and the
    torso's half yaw's sine and cosine (T,); lengths and layout offsets in m, the squares as
    for _arm_chain."""
    n = shoulder.shape[0]
    pos, quat = np.empty((n, 5, 3)), np.empty((n, 5, 4))
    elbow, reached = np.empty(3), np.empty(3)
    for t in range(n):
        s = shoulder[t]
        _arm_chain(s, wrist[t], upper_arm_m, forearm_m, upper_arm_sq_m2, sq_difference_m2, elbow, reached)
        f0, f1, f2 = reached[0] - elbow[0], reached[1] - elbow[1], reached[2] - elbow[2]
        m = max(_norm3(f0, f1, f2), 1e-12)
        f0, f1, f2 = f0 / m, f1 / m, f2 / m
        half = 0.5 * hand_len_m
        for k in range(3):
            pos[t, 0, k] = 0.5 * (s[k] + elbow[k])
            pos[t, 1, k] = 0.5 * (elbow[k] + reached[k])
        pos[t, 2, 0], pos[t, 2, 1], pos[t, 2, 2] = reached[0] + half * f0, reached[1] + half * f1, reached[2] + half * f2
        _quat_z_to(elbow[0] - s[0], elbow[1] - s[1], elbow[2] - s[2], quat[t, 0])
        _quat_z_to(reached[0] - elbow[0], reached[1] - elbow[1], reached[2] - elbow[2], quat[t, 1])
        _quat_z_to(f0, f1, f2, quat[t, 2])
        a0, a1 = facing[t, 0], facing[t, 1]
        # torso: below the shoulder, beside it (side = (-a1, a0, 0)) and behind it (facing)
        pos[t, 3, 0] = ((s[0] + 0.0) - sideways_m * (-a1)) - behind_m * a0
        pos[t, 3, 1] = ((s[1] + 0.0) - sideways_m * a0) - behind_m * a1
        pos[t, 3, 2] = ((s[2] + (-below_m)) - sideways_m * 0.0) - behind_m * 0.0
        pos[t, 4, 0], pos[t, 4, 1], pos[t, 4, 2] = pos[t, 3, 0] + 0.0, pos[t, 3, 1] + 0.0, pos[t, 3, 2] + head_above_m
        quat[t, 3, 0], quat[t, 3, 1], quat[t, 3, 2], quat[t, 3, 3] = 0.0, 0.0, sin_half_yaw[t], cos_half_yaw[t]
        quat[t, 4, 0], quat[t, 4, 1], quat[t, 4, 2], quat[t, 4, 3] = 0.0, 0.0, 0.0, 1.0
    return pos, quat
