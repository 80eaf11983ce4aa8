"""Compiled loops of the reachability memory and of the interval C-obstacle test (numba).

Each has a plain numpy reference beside it (`*_reference`), which is the documentation of
what the loop computes; tests/test_memory.py checks them against each other.
"""

from __future__ import annotations

import numpy as np
from scipy import ndimage

from ..compiled import compiled

MM_TO_M_F32 = np.float32(1e-3)


@compiled
def voxels_seen_free(pix: np.ndarray, far_m: np.ndarray, clear_m: np.ndarray) -> np.ndarray:
    """Per voxel (N,): some camera c sees it free, i.e. pix[c, n] >= 0 and the voxel's far
    depth far_m[c, n] (its centre's depth + half diagonal + tolerance) lies in front of
    clear_m[pix[c, n]] (the cameras' dilated clear-until maps, concatenated)."""
    n_cams, n = pix.shape
    out = np.zeros(n, dtype=np.bool_)
    for v in range(n):
        for c in range(n_cams):
            p = pix[c, v]
            if p >= 0 and far_m[c, v] < clear_m[p]:
                out[v] = True
                break
    return out


def voxels_seen_free_reference(pix: np.ndarray, far_m: np.ndarray, clear_m: np.ndarray) -> np.ndarray:
    """numpy reference of voxels_seen_free."""
    looked = clear_m[np.maximum(pix, 0)]
    return np.any((pix >= 0) & (far_m < looked), axis=0)


@compiled
def _erode_first_axis(free: np.ndarray, k: int) -> np.ndarray:
    """out[i, j, l] = every voxel within k of i along the first axis exists and is free."""
    n, ny, nz = free.shape
    out = np.zeros((n, ny, nz), dtype=np.bool_)
    prefix = np.zeros(n + 1, dtype=np.int64)
    for j in range(ny):
        for m in range(nz):
            for i in range(n):
                prefix[i + 1] = prefix[i] + (1 if free[i, j, m] else 0)
            for i in range(k, n - k):
                out[i, j, m] = prefix[i + k + 1] - prefix[i - k] == 2 * k + 1
    return out


@compiled
def erode_box(free: np.ndarray, k: int) -> np.ndarray:
    """Voxels (nx, ny, nz) whose whole (2k+1)^3 box is free, outside the grid not free."""
    if k <= 0:
        return free.copy()
    a = _erode_first_axis(free, k)
    b = _erode_first_axis(np.ascontiguousarray(a.transpose(1, 0, 2)), k).transpose(1, 0, 2)
    return _erode_first_axis(np.ascontiguousarray(b.transpose(2, 1, 0)), k).transpose(2, 1, 0).copy()


def erode_box_reference(free: np.ndarray, k: int) -> np.ndarray:
    """numpy/scipy reference of erode_box."""
    if k <= 0:
        return free.copy()
    return ndimage.minimum_filter(free.astype(np.uint8), size=2 * k + 1, mode="constant", cval=0).astype(bool)


@compiled
def fill_membership_intervals(
    cell_offsets: np.ndarray,
    pixel: np.ndarray,
    front_mm: np.ndarray,
    back_mm: np.ndarray,
    lo_m: np.ndarray,
    hi_m: np.ndarray,
    again_m: np.ndarray,
    cells: np.ndarray,
    memo: np.ndarray,
) -> None:
    """As kernels.fill_membership with each pixel's possibly occupied depths [U1, E1] U
    [U2, inf): 1 if some entry has back >= again_m (U2 - eps), or back >= lo_m (U1 - eps)
    and front <= hi_m (E1 + eps) (float32 (P,) each), else 0; memo -1 = not yet computed."""
    scale = MM_TO_M_F32
    for c in cells:
        if memo[c] >= 0:
            continue
        hit = 0
        for k in range(cell_offsets[c], cell_offsets[c + 1]):
            p = pixel[k]
            back = np.float32(back_mm[k]) * scale
            if back >= again_m[p] or (back >= lo_m[p] and np.float32(front_mm[k]) * scale <= hi_m[p]):
                hit = 1
                break
        memo[c] = hit


def membership_intervals_reference(
    cell_offsets: np.ndarray,
    pixel: np.ndarray,
    front_mm: np.ndarray,
    back_mm: np.ndarray,
    lo_m: np.ndarray,
    hi_m: np.ndarray,
    again_m: np.ndarray,
    cells: np.ndarray,
) -> np.ndarray:
    """numpy reference of fill_membership_intervals on a fresh memo: membership (K,) of cells."""
    back = back_mm.astype(np.float32) * MM_TO_M_F32
    front = front_mm.astype(np.float32) * MM_TO_M_F32
    hit = (back >= again_m[pixel]) | ((back >= lo_m[pixel]) & (front <= hi_m[pixel]))
    cell_of = np.repeat(np.arange(len(cell_offsets) - 1), np.diff(cell_offsets))
    per_cell = np.zeros(len(cell_offsets) - 1, dtype=bool)
    np.logical_or.at(per_cell, cell_of[hit], True)
    return per_cell[cells]
