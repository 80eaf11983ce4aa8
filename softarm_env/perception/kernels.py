"""Compiled loops of the per-step and per-frame perception work (numba, cached on disk).

Each kernel does, element for element, the same IEEE operations in the same order as the
numpy expression it replaced, so its results are bit for bit those of that expression
(episodes recorded before the kernels replay unchanged: tests/test_structure.py). Where
numpy would call BLAS (`@`), whose operation order depends on the CPU, the product stays
in numpy and is passed in. Notes on orders that matter:
- a sum of three terms over a row is (x0 + x1) + x2 (numpy's add.reduce, np.linalg.norm);
- np.einsum's three-term dot product is (x0 + x2) + x1;
- float32 stays float32 (NEP 50: a Python float next to a float32 array is a float32).
"""

from __future__ import annotations

import numpy as np
from numba import njit

MM_TO_M_F32 = np.float32(1e-3)


@njit(cache=True, nogil=True)
def fill_membership(cell_offsets: np.ndarray, pixel: np.ndarray, back_mm: np.ndarray,
                    threshold_m: np.ndarray, cells: np.ndarray, memo: np.ndarray) -> None:
    """For each cell of `cells` (K,) whose memo (int8 (N,)) is still -1: 1 if some table
    entry of it has far side back_mm * 1e-3 >= threshold_m[pixel] (float32 (P,), the
    frame's U less the margin), else 0. Table arrays as in ManipulatorDepthTable."""
    scale = MM_TO_M_F32
    for c in cells:
        if memo[c] >= 0:
            continue
        hit = 0
        for k in range(cell_offsets[c], cell_offsets[c + 1]):
            if np.float32(back_mm[k]) * scale >= threshold_m[pixel[k]]:
                hit = 1
                break
        memo[c] = hit


@njit(cache=True, nogil=True)
def fill_d_min(cell_offsets: np.ndarray, pixel: np.ndarray, front_mm: np.ndarray, frame_m: np.ndarray,
               cells: np.ndarray, memo: np.ndarray) -> None:
    """For each cell of `cells` (K,) whose memo (float64 (N,)) is NaN: the smallest
    frame_m[pixel] - front_mm * 1e-3 over its entries (float32 arithmetic; +inf if none)."""
    scale = MM_TO_M_F32
    for c in cells:
        if not np.isnan(memo[c]):
            continue
        best = np.float32(np.inf)
        for k in range(cell_offsets[c], cell_offsets[c + 1]):
            v = frame_m[pixel[k]] - np.float32(front_mm[k]) * scale
            if v < best:
                best = v
        memo[c] = best


@njit(cache=True, nogil=True)
def _capsule_prep(p0: np.ndarray, p1: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    axis = p1 - p0
    den = np.empty(axis.shape[0])
    for s in range(axis.shape[0]):
        den[s] = max((axis[s, 0] * axis[s, 0] + axis[s, 1] * axis[s, 1]) + axis[s, 2] * axis[s, 2], 1e-12)
    return axis, den


@njit(cache=True, nogil=True)
def _gap(p0: np.ndarray, axis: np.ndarray, den: np.ndarray, radius_m: np.ndarray,
         x: float, y: float, z: float) -> float:
    best = np.inf
    for s in range(axis.shape[0]):
        r0, r1, r2 = x - p0[s, 0], y - p0[s, 1], z - p0[s, 2]
        t = ((r0 * axis[s, 0] + r2 * axis[s, 2]) + r1 * axis[s, 1]) / den[s]
        t = min(max(t, 0.0), 1.0)
        d0, d1, d2 = r0 - t * axis[s, 0], r1 - t * axis[s, 1], r2 - t * axis[s, 2]
        g = np.sqrt((d0 * d0 + d1 * d1) + d2 * d2) - radius_m[s]
        if s == 0 or g < best:
            best = g
    return best


@njit(cache=True, nogil=True)
def capsule_gaps_m(p0: np.ndarray, p1: np.ndarray, radius_m: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Gap (N,) in m from each point (N, 3) to the nearest capsule p0 -> p1 (S, 3), radii
    (S,); negative inside."""
    axis, den = _capsule_prep(p0, p1)
    out = np.empty(points.shape[0])
    for n in range(points.shape[0]):
        out[n] = _gap(p0, axis, den, radius_m, points[n, 0], points[n, 1], points[n, 2])
    return out


@njit(cache=True, nogil=True)
def min_capsule_gap_m(p0: np.ndarray, p1: np.ndarray, radius_m: np.ndarray, points: np.ndarray) -> float:
    """Smallest gap (m) of capsule_gaps_m over the points (+inf without points)."""
    axis, den = _capsule_prep(p0, p1)
    best = np.inf
    for n in range(points.shape[0]):
        g = _gap(p0, axis, den, radius_m, points[n, 0], points[n, 1], points[n, 2])
        if g < best:
            best = g
    return best
