"""Cartesian arm-to-obstacle distance estimated in depth space (after Flacco et al., 2012).

Every obstacle pixel is back-projected to its surface point; the unseen space behind it
(the grey area) is the ray segment from that point to the far plane. The estimate is the
smallest distance between the arm's capsules at q and these segments: a lower bound of the
distance to anything the camera cannot rule out. A depth difference along one ray
(d_min) over-estimates the true distance when the arm and obstacle are side by side;
this one does not.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from .camera_model import PinholeCamera
from .kernels import capsule_gaps_m, min_capsule_gap_m, ray_samples
from .visibility import camera_sphere_exit, dilate_min, seen_free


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


UNKNOWN_SEARCH_M = 0.5  # distances beyond this from the arm's reach are not looked for
SAMPLES_PER_RAY = 24
MAX_RAYS = 2048  # per camera, evenly thinned beyond this
_FRACTIONS = np.linspace(0.0, 1.0, SAMPLES_PER_RAY)


def unknown_points(
    cameras: list[PinholeCamera],
    occupied_from_m: list[np.ndarray],
    clear_m: list[np.ndarray],
    person_m: list[np.ndarray],
    centre_m: np.ndarray,
    radius_m: float,
    exempt: list[Callable[[np.ndarray], np.ndarray]] | None = None,
    tolerance_m: float = 0.0,
    clear_slack_m: list[np.ndarray] | None = None,
    gaps_m: list[tuple[np.ndarray, np.ndarray]] | None = None,
    memory_free: Callable[[np.ndarray], np.ndarray] | None = None,
) -> tuple[np.ndarray, float]:
    """Points (N, 3) sampling the space no camera saw free within a sphere (the arm's reach
    plus UNKNOWN_SEARCH_M), and the largest sampling step (m) along a ray. occupied_from_m:
    the depth where each camera's possibly occupied space starts (S of
    visibility.possibly_occupied_from_m); clear_m: each camera's clear-until depth; person_m:
    each camera's seen people's depth; exempt[c](points) -> bool: points of camera c's rays
    not counted (the present arm's grown shape in c's frame) unless they are a seen person's
    surface. Seen free: as in the C-obstacle (one pixel of slack, tolerance_m); clear_slack_m:
    dilate_min of each clear map, if the caller has it. gaps_m: per camera (E, U2) maps of
    the body model (samples strictly between them are not possibly occupied);
    memory_free(points) -> bool: points the reachability memory says no person can reach."""
    slack = [dilate_min(c) for c in clear_m] if clear_slack_m is None else clear_slack_m
    kept, step = [], 0.0
    for i, (cam, u, seen) in enumerate(zip(cameras, occupied_from_m, person_m)):
        u = np.asarray(u, dtype=np.float64).reshape(-1)
        rays = np.flatnonzero(np.isfinite(u))
        if rays.size > MAX_RAYS:
            rays = rays[np.linspace(0, rays.size - 1, MAX_RAYS).astype(int)]
        dirs = cam.ray_directions()[rays]
        origin = np.asarray(cam.position_m, float)
        t_end = np.minimum(camera_sphere_exit(cam, centre_m, radius_m, rays), cam.far_m)
        t0 = np.maximum(u[rays], cam.near_m)
        ok = t_end > t0
        if not ok.any():
            continue
        t0, t_end, dirs = t0[ok], t_end[ok], dirs[ok]
        t, pts = ray_samples(origin, dirs, t0, t_end, _FRACTIONS)  # (R, S), (R * S, 3)
        step = max(step, float(((t_end - t0) / (SAMPLES_PER_RAY - 1)).max()))
        keep = np.ones(len(pts), dtype=bool)
        for j, other in enumerate(cameras):
            if j != i:
                keep &= ~seen_free(other, slack[j], pts, tolerance_m)
        if gaps_m is not None:
            end = np.asarray(gaps_m[i][0], dtype=np.float64).reshape(-1)[rays[ok]]
            again = np.asarray(gaps_m[i][1], dtype=np.float64).reshape(-1)[rays[ok]]
            keep &= ~((t > end[:, None]) & (t < again[:, None])).reshape(-1)
        surface = np.zeros(t.shape, dtype=bool)  # a seen person's surface is always kept
        surface[:, 0] = np.asarray(seen, dtype=np.float64).reshape(-1)[rays[ok]] == u[rays[ok]]
        surface = surface.reshape(-1)
        if memory_free is not None:
            keep &= ~memory_free(pts) | surface
        if exempt is not None:
            keep &= ~exempt[i](pts) | surface
        kept.append(pts[keep])
    points = np.concatenate(kept) if kept else np.empty((0, 3))
    return points, step


def seen_surface_points(cameras: list[PinholeCamera], person_m: list[np.ndarray]) -> np.ndarray:
    """The seen people's surface points (N, 3) in m: each camera's person pixels (finite
    entries of its (H, W) z-depth map person_m) back-projected along their rays."""
    out = []
    for cam, depth in zip(cameras, person_m):
        d = np.asarray(depth, dtype=np.float64).reshape(-1)
        pixels = np.flatnonzero(np.isfinite(d))
        out.append(np.asarray(cam.position_m, float) + d[pixels, None] * cam.ray_directions()[pixels])
    return np.concatenate(out) if out else np.empty((0, 3))


def distance_to_points(p0: np.ndarray, p1: np.ndarray, radius_m: np.ndarray, points: np.ndarray, spacing_m: float) -> float:
    """Lower bound (m, >= 0; +inf without points) of the distance from capsules p0 -> p1
    (S, 3) with radii (S,) to the sampled space: nearest point less half the spacing."""
    if len(points) == 0:
        return float("inf")
    return float(max(0.0, min_capsule_gap_m(*_as_f64(p0, p1, radius_m, points)) - 0.5 * spacing_m))


def point_capsule_gap_m(p0: np.ndarray, p1: np.ndarray, radius_m: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Gap (N,) in m from each point to the nearest of the capsules p0 -> p1 (S, 3), radii (S,)
    (negative inside)."""
    return capsule_gaps_m(*_as_f64(p0, p1, radius_m, points))


def _as_f64(*arrays) -> tuple[np.ndarray, ...]:
    return tuple(np.ascontiguousarray(a, dtype=np.float64) for a in arrays)


def cartesian_distance_m(
    camera: PinholeCamera, obstacle_depth_m: np.ndarray, p0: np.ndarray, p1: np.ndarray, radius_m: np.ndarray
) -> float:
    """One camera's estimate (m, >= 0; +inf if nothing is seen): the distance from capsules
    p0 -> p1 (S, 3), radii (S,) to the obstacle and its grey area in `obstacle_depth_m`
    (H, W), by the same sampling as the fused estimate of the sensing pipeline."""
    u = np.asarray(obstacle_depth_m, dtype=np.float64)
    centre = 0.5 * (np.asarray(p0, float).mean(axis=0) + np.asarray(p1, float).mean(axis=0))
    points, step = unknown_points([camera], [u], [u], [u], centre, camera.far_m)
    return distance_to_points(p0, p1, radius_m, points, step)
