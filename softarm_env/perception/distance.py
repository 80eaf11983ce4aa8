"""Cartesian arm-to-obstacle distance estimated in depth space (after Flacco et al., 2012).

Every obstacle pixel is back-projected to its surface point; the unseen space behind it
(the grey area) is the ray segment from that point to the far plane. The estimate is the
smallest distance between the arm's capsules at q and these segments: a lower bound of the
distance to anything the camera cannot rule out. A depth difference along one ray
(d_min) over-estimates the true distance when the arm and obstacle are side by side;
this one does not.
"""

from __future__ import annotations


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


def grey_segments(camera: PinholeCamera, obstacle_depth_m: np.ndarray,
                  max_points: int = 4096) -> tuple[np.ndarray, np.ndarray]:
    """(seen surface points, far ends) (V, 3) of the obstacle pixels' grey-area segments;
    evenly thinned to max_points to bound the cost at high resolution."""
    depth = np.asarray(obstacle_depth_m, dtype=np.float64).reshape(-1)
    valid = np.flatnonzero(np.isfinite(depth))
    if valid.size > max_points:
        valid = valid[np.linspace(0, valid.size - 1, max_points).astype(int)]
    dirs = camera.ray_directions()[valid]
    origin = np.asarray(camera.position_m, float)
    return origin + depth[valid, None] * dirs, origin + camera.far_m * dirs


def distance_to_segments(p0: np.ndarray, p1: np.ndarray, radius_m: np.ndarray,
                         near_pts: np.ndarray, far_pts: np.ndarray) -> float:
    """Distance (m, >= 0; +inf if there is no segment) from capsules p0 -> p1 (S, 3) with
    radii (S,) to the segments near_pts -> far_pts (V, 3)."""
    if len(near_pts) == 0:
        return float("inf")
    dist = segment_distance(p0[:, None, :], p1[:, None, :], near_pts[None], far_pts[None])  # (S, V)
    return float(max(0.0, np.min(dist - np.asarray(radius_m)[:, None])))


def cartesian_distance_m(camera: PinholeCamera, obstacle_depth_m: np.ndarray, p0: np.ndarray,
                         p1: np.ndarray, radius_m: np.ndarray, max_points: int = 4096) -> float:
    """Distance (m, >= 0; +inf if nothing is seen) from capsules p0 -> p1 (S, 3), radii (S,)
    to the obstacle and its grey area seen by `camera` in `obstacle_depth_m` (H, W)."""
    return distance_to_segments(p0, p1, radius_m, *grey_segments(camera, obstacle_depth_m, max_points))
