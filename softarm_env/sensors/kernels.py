"""Compiled per-pixel loops of the simulated depth camera (numba, cached on disk), each
with the numpy expression it computes beside it (`*_reference`, tested against it in
tests/test_camera_kernels.py)."""

from __future__ import annotations

import numpy as np

from ..compiled import compiled


@compiled
def metric_depth(
    zbuffer: np.ndarray, far_times_near_m2: float, far_minus_near_m: float, far_m: float, max_range_m: float
) -> np.ndarray:
    """z-depth (H, W) in m from pybullet's z-buffer (H, W) in [0, 1]: far near / (far - (far -
    near) z); +inf where nothing was hit (z >= 1) or beyond max_range_m."""
    h, w = zbuffer.shape
    out = np.empty((h, w))
    for r in range(h):
        for c in range(w):
            z = zbuffer[r, c]
            d = far_times_near_m2 / (far_m - far_minus_near_m * z)
            out[r, c] = np.inf if (z >= 1.0 or d > max_range_m) else d
    return out


@compiled
def segment_masks(segmentation: np.ndarray, person_ids: np.ndarray, arm_id: int) -> tuple[np.ndarray, np.ndarray]:
    """(person, arm) bool masks (H, W): the first surface is one of person_ids / is arm_id."""
    h, w = segmentation.shape
    person, arm = np.zeros((h, w), dtype=np.bool_), np.zeros((h, w), dtype=np.bool_)
    for r in range(h):
        for c in range(w):
            s = segmentation[r, c]
            arm[r, c] = s == arm_id
            for body in person_ids:
                if s == body:
                    person[r, c] = True
                    break
    return person, arm


@compiled
def noisy_depth(
    depth_m: np.ndarray,
    normal: np.ndarray,
    uniform: np.ndarray,
    std_base_m: float,
    std_per_m2: float,
    max_range_m: float,
    dropout_probability: float,
) -> np.ndarray:
    """depth + normal * (base + per_m2 depth^2) where finite; +inf beyond max_range_m or where
    nothing was measured; NaN where uniform < dropout_probability. Arrays (H, W)."""
    h, w = depth_m.shape
    out = np.empty((h, w))
    for r in range(h):
        for c in range(w):
            d = depth_m[r, c]
            finite = np.isfinite(d)
            v = d + normal[r, c] * ((std_base_m + std_per_m2 * (d * d)) if finite else 0.0)
            if v > max_range_m or not finite:
                v = np.inf
            out[r, c] = np.nan if uniform[r, c] < dropout_probability else v
    return out


# ------------------------------------------------------------------ numpy references
def metric_depth_reference(
    zbuffer: np.ndarray, far_times_near_m2: float, far_minus_near_m: float, far_m: float, max_range_m: float
) -> np.ndarray:
    """numpy reference of `metric_depth`."""
    z = np.asarray(zbuffer, dtype=float)
    with np.errstate(divide="ignore"):
        d = far_times_near_m2 / (far_m - far_minus_near_m * z)
    return np.where((z >= 1.0) | (d > max_range_m), np.inf, d)


def segment_masks_reference(segmentation: np.ndarray, person_ids: np.ndarray, arm_id: int) -> tuple[np.ndarray, np.ndarray]:
    """numpy reference of `segment_masks`."""
    return np.isin(segmentation, person_ids), segmentation == arm_id


def noisy_depth_reference(
    depth_m: np.ndarray,
    normal: np.ndarray,
    uniform: np.ndarray,
    std_base_m: float,
    std_per_m2: float,
    max_range_m: float,
    dropout_probability: float,
) -> np.ndarray:
    """numpy reference of `noisy_depth`."""
    finite = np.isfinite(depth_m)
    with np.errstate(invalid="ignore"):
        v = depth_m + normal * np.where(finite, std_base_m + std_per_m2 * depth_m**2, 0.0)
    v = np.where((v > max_range_m) | ~finite, np.inf, v)
    return np.where(uniform < dropout_probability, np.nan, v)
