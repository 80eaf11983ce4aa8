"""Cartesian arm-to-obstacle distance estimated in depth space (after Flacco et al., 2012).

Every obstacle pixel is back-projected to its surface point; the unseen space behind it
(the grey area) is the ray segment from that point to the far plane. The estimate is the
smallest distance between the arm's capsules at q and these segments: a lower bound of the
distance to anything the camera cannot rule out. A depth difference along one ray
(d_min) over-estimates the true distance when the arm and obstacle are side by side;
this one does not.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from .camera_model import PinholeCamera


def segment_distance(a0: np.ndarray, a1: np.ndarray, b0: np.ndarray, b1: np.ndarray) -> np.ndarray:
    """Smallest distance between segments a0-a1 and b0-b1, broadcast over leading axes (..., 3)."""
    d1, d2, r = a1 - a0, b1 - b0, a0 - b0
    a = np.sum(d1 * d1, axis=-1)
    e = np.sum(d2 * d2, axis=-1)
    f = np.sum(d2 * r, axis=-1)
    c = np.sum(d1 * r, axis=-1)
    b = np.sum(d1 * d2, axis=-1)
    denom = a * e - b * b
    eps = 1e-12
    s = np.where(denom > eps, np.clip((b * f - c * e) / np.maximum(denom, eps), 0.0, 1.0), 0.0)
    t = (b * s + f) / np.maximum(e, eps)
    # clamp t and recompute s where needed
    s = np.where(t < 0.0, np.clip(-c / np.maximum(a, eps), 0.0, 1.0), s)
    s = np.where(t > 1.0, np.clip((b - c) / np.maximum(a, eps), 0.0, 1.0), s)
    t = np.clip(t, 0.0, 1.0)
    p = a0 + s[..., None] * d1
    q = b0 + t[..., None] * d2
    return np.linalg.norm(p - q, axis=-1)


def cartesian_distance_m(camera: PinholeCamera, obstacle_depth_m: np.ndarray, p0: np.ndarray,
                         p1: np.ndarray, radius_m: np.ndarray, max_points: int = 4096) -> float:
    """Distance (m, >= 0; +inf if nothing is seen) from capsules p0 -> p1 (S, 3), radii (S,)
    to the obstacle and its grey area seen by `camera` in `obstacle_depth_m` (H, W)."""
    depth = np.asarray(obstacle_depth_m, dtype=np.float64).reshape(-1)
    valid = np.flatnonzero(np.isfinite(depth))
    if valid.size == 0:
        return float("inf")
    if valid.size > max_points:  # evenly thinned; keeps the cost bounded at high resolution
        valid = valid[np.linspace(0, valid.size - 1, max_points).astype(int)]
    dirs = camera.ray_directions()[valid]
    origin = np.asarray(camera.position_m, float)
    near_pts = origin + depth[valid, None] * dirs              # (V, 3) seen surface
    far_pts = origin + camera.far_m * dirs                     # end of the grey area
    dist = segment_distance(p0[:, None, :], p1[:, None, :], near_pts[None], far_pts[None])  # (S, V)
    return float(max(0.0, np.min(dist - np.asarray(radius_m)[:, None])))


def combined_cartesian_distance_m(cameras: Sequence[PinholeCamera], frames: Sequence[np.ndarray],
                                  p0: np.ndarray, p1: np.ndarray, radius_m: np.ndarray) -> float:
    """With several cameras the unknown region is the intersection of each camera's
    obstacle-plus-grey-area, so its distance is at least the largest per-camera one."""
    return max(cartesian_distance_m(c, f, p0, p1, radius_m) for c, f in zip(cameras, frames))
