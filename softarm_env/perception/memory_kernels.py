"""Compiled loops of the reachability memory and of the interval C-obstacle test (numba).

Each has a plain numpy reference beside it (`*_reference`), which is the documentation of
what the loop computes; tests/test_memory.py checks them against each other.
"""

from __future__ import annotations

import numpy as np
from scipy import ndimage

from ..compiled import compiled
from .kernels import _capsule_prep, _gap, capsule_gaps_m_reference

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
def voxels_seen_free_one(pix: np.ndarray, far_m: np.ndarray, clear_m: np.ndarray) -> np.ndarray:
    """voxels_seen_free for one camera: per voxel (N,) far_m[n] < clear_m[pix[n]], where
    pix (N,) indexes the camera's dilated clear-until map (flat) and a voxel the camera
    cannot see wholly points at a last entry of clear_m that is -inf (never true)."""
    n = pix.shape[0]
    out = np.empty(n, dtype=np.bool_)
    for v in range(n):
        out[v] = far_m[v] < clear_m[pix[v]]
    return out


def voxels_seen_free_one_reference(pix: np.ndarray, far_m: np.ndarray, clear_m: np.ndarray) -> np.ndarray:
    """numpy reference of voxels_seen_free_one."""
    return far_m < clear_m[pix]


@compiled
def frame_maps(
    depth_m: np.ndarray, person: np.ndarray, arm: np.ndarray, clear_m: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per pixel (H, W) of a delivered frame (depth: +inf no return, NaN dropped out; person,
    arm: bool masks; clear_m: its clear-until map): the memory's clear-until map (a static
    surface, finite and neither person nor arm, hides what lies behind it: its depth, else
    clear_m), the seen people's depth (+inf elsewhere, as DepthFrame.obstacle_m) and the
    unseen pixels (the arm's, or dropped out)."""
    h, w = depth_m.shape
    memory_clear = np.empty((h, w))
    person_m = np.empty((h, w))
    unseen = np.empty((h, w), dtype=np.bool_)
    for r in range(h):
        for c in range(w):
            d = depth_m[r, c]
            finite = np.isfinite(d)
            memory_clear[r, c] = d if finite and not person[r, c] and not arm[r, c] else clear_m[r, c]
            person_m[r, c] = d if finite and person[r, c] else np.inf
            unseen[r, c] = arm[r, c] or d != d
    return memory_clear, person_m, unseen


def frame_maps_reference(
    depth_m: np.ndarray, person: np.ndarray, arm: np.ndarray, clear_m: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """numpy reference of frame_maps."""
    static = ~person & ~arm & np.isfinite(depth_m)
    return (
        np.where(static, depth_m, clear_m),
        np.where(person & np.isfinite(depth_m), depth_m, np.inf),
        arm | np.isnan(depth_m),
    )


@compiled
def voxels_hold(points: np.ndarray, origin: np.ndarray, voxel_m: float, n: int, flags: np.ndarray) -> np.ndarray:
    """bool (N,): the flag (flat (n^3,)) of the voxel each point (N, 3) lies in, of a cubic
    grid of n^3 voxels of side voxel_m from corner origin (3,); False outside the grid."""
    out = np.zeros(points.shape[0], dtype=np.bool_)
    for i in range(points.shape[0]):
        a = np.floor((points[i, 0] - origin[0]) / voxel_m)
        b = np.floor((points[i, 1] - origin[1]) / voxel_m)
        c = np.floor((points[i, 2] - origin[2]) / voxel_m)
        if 0 <= a < n and 0 <= b < n and 0 <= c < n:
            out[i] = flags[(np.int64(a) * n + np.int64(b)) * n + np.int64(c)]
    return out


def voxels_hold_reference(points: np.ndarray, origin: np.ndarray, voxel_m: float, n: int, flags: np.ndarray) -> np.ndarray:
    """numpy reference of voxels_hold."""
    ijk = np.floor((np.asarray(points, float) - origin) / voxel_m)
    inside = np.all((ijk >= 0) & (ijk < n), axis=1)
    ijk = np.where(inside[:, None], ijk, 0).astype(np.int64)
    return inside & flags[(ijk[:, 0] * n + ijk[:, 1]) * n + ijk[:, 2]]


WORD_BITS = 64  # erode_box packs a row along the last axis into one uint64 when it fits


@compiled
def erode_box(free: np.ndarray, k: int) -> np.ndarray:
    """Voxels (nx, ny, nz) whose whole (2k+1)^3 box is free, outside the grid not free (a
    box erosion of `free`, bool, by a cube of 2k+1 voxels). Rows along the last axis of at
    most 64 voxels are packed into one word each (erode_box_bits); longer ones are counted
    (erode_box_runs)."""
    if k <= 0:
        return free.copy()
    nx, ny, nz = free.shape
    if 2 * k + 1 > nx or 2 * k + 1 > ny or 2 * k + 1 > nz:  # every box leaves the grid
        return np.zeros((nx, ny, nz), dtype=np.bool_)
    if nz <= WORD_BITS:
        return erode_box_bits(free, k)
    return erode_box_runs(free, k)


@compiled
def pack_rows(free: np.ndarray) -> np.ndarray:
    """Words (nx, ny) uint64 of a bool grid (nx, ny, nz <= 64): bit m of word (i, j) is
    free[i, j, m]."""
    nx, ny, nz = free.shape
    one = np.uint64(1)
    words = np.zeros((nx, ny), dtype=np.uint64)
    for i in range(nx):
        for j in range(ny):
            w = np.uint64(0)
            for m in range(nz):
                if free[i, j, m]:
                    w |= one << np.uint64(m)
            words[i, j] = w
    return words


@compiled
def unpack_rows(words: np.ndarray, nz: int) -> np.ndarray:
    """The bool grid (nx, ny, nz) of pack_rows' words (nx, ny)."""
    nx, ny = words.shape
    one = np.uint64(1)
    out = np.empty((nx, ny, nz), dtype=np.bool_)
    for i in range(nx):
        for j in range(ny):
            w = words[i, j]
            for m in range(nz):
                out[i, j, m] = (w >> np.uint64(m)) & one
    return out


@compiled
def erode_rows(words: np.ndarray, k: int) -> np.ndarray:
    """erode_box (k >= 1) of a grid packed by pack_rows: along the last axis a voxel stays
    iff its word and the word shifted by 1..k either way have its bit (a shift brings in
    zeros: outside the grid is not free); along the other two a word is the AND of the
    2k+1 words around it (zero within k of the edge). Inner loops run along rows."""
    nx, ny = words.shape
    along = words.copy()
    for d in range(1, k + 1):
        shift = np.uint64(d)
        for i in range(nx):
            for j in range(ny):
                w = words[i, j]
                along[i, j] &= (w >> shift) & (w << shift)
    rows = np.zeros((nx, ny), dtype=np.uint64)  # along the second axis
    for i in range(nx):
        for j in range(k, ny - k):
            rows[i, j] = along[i, j - k]
        for d in range(1 - k, k + 1):
            for j in range(k, ny - k):
                rows[i, j] &= along[i, j + d]
    out = np.zeros((nx, ny), dtype=np.uint64)  # along the first axis
    for i in range(k, nx - k):
        for j in range(ny):
            out[i, j] = rows[i - k, j]
        for d in range(1 - k, k + 1):
            for j in range(ny):
                out[i, j] &= rows[i + d, j]
    return out


@compiled
def erode_box_bits(free: np.ndarray, k: int) -> np.ndarray:
    """erode_box for nz <= 64 and k >= 1, on rows packed into words (pack_rows, erode_rows,
    unpack_rows)."""
    return unpack_rows(erode_rows(pack_rows(free), k), free.shape[2])


@compiled
def erode_box_runs(free: np.ndarray, k: int) -> np.ndarray:
    """erode_box for any shape, k >= 1: a window count of free voxels along each axis in
    turn (a voxel stays iff all 2k+1 are)."""
    nx, ny, nz = free.shape
    w = 2 * k + 1
    a = np.zeros((nx, ny, nz), dtype=np.bool_)
    run = np.zeros((ny, nz), dtype=np.int64)  # free voxels in a row ending at i, per (j, m)
    for i in range(nx):
        for j in range(ny):
            for m in range(nz):
                run[j, m] = run[j, m] + 1 if free[i, j, m] else 0
                if run[j, m] >= w:
                    a[i - k, j, m] = True
    b = np.zeros((nx, ny, nz), dtype=np.bool_)
    row = np.zeros(nz, dtype=np.int64)
    for i in range(nx):
        row[:] = 0
        for j in range(ny):
            for m in range(nz):
                row[m] = row[m] + 1 if a[i, j, m] else 0
                if row[m] >= w:
                    b[i, j - k, m] = True
    out = np.zeros((nx, ny, nz), dtype=np.bool_)
    for i in range(nx):
        for j in range(ny):
            count = 0
            for m in range(nz):
                count = count + 1 if b[i, j, m] else 0
                if count >= w:
                    out[i, j, m - k] = True
    return out


def erode_box_reference(free: np.ndarray, k: int) -> np.ndarray:
    """numpy/scipy reference of erode_box (and of erode_box_bits, erode_box_runs; erode_rows on
    pack_rows' words)."""
    if k <= 0:
        return free.copy()
    return ndimage.minimum_filter(free.astype(np.uint8), size=2 * k + 1, mode="constant", cval=0).astype(bool)


@compiled
def voxels_inside_capsules(
    p0: np.ndarray,
    p1: np.ndarray,
    radius_m: np.ndarray,
    origin: np.ndarray,
    voxel_m: float,
    n: int,
    grow_m: float,
    below_m: float,
    out: np.ndarray,
) -> None:
    """Set out[a, b, c] (bool (n, n, n)) for the voxels whose centre origin + ((a, b, c) +
    0.5) voxel_m lies less than below_m (<= grow_m) from the nearest capsule p0 -> p1 (S, 3),
    radii (S,), the gap of perception.kernels.capsule_gaps_m. The nearest is below it iff
    one capsule is, which can only be within the capsule's radius plus grow_m of its segment:
    each capsule is tested over the voxels of its segment's box grown by that (and a voxel)."""
    axis, den = _capsule_prep(p0, p1)
    for s in range(p0.shape[0]):
        lo = np.empty(3, dtype=np.int64)
        hi = np.empty(3, dtype=np.int64)
        reach = radius_m[s] + grow_m
        for k in range(3):
            a = (min(p0[s, k], p1[s, k]) - reach - origin[k]) / voxel_m
            b = (max(p0[s, k], p1[s, k]) + reach - origin[k]) / voxel_m
            lo[k] = max(int(np.floor(a)) - 1, 0) if a > -1.0 else 0
            hi[k] = min(int(np.ceil(b)) + 1, n) if b < n + 1.0 else n
        p0_s, axis_s, den_s, r_s = p0[s : s + 1], axis[s : s + 1], den[s : s + 1], radius_m[s : s + 1]
        for a in range(lo[0], hi[0]):
            x = origin[0] + (a + 0.5) * voxel_m
            for b in range(lo[1], hi[1]):
                y = origin[1] + (b + 0.5) * voxel_m
                for c in range(lo[2], hi[2]):
                    if _gap(p0_s, axis_s, den_s, r_s, x, y, origin[2] + (c + 0.5) * voxel_m) < below_m:
                        out[a, b, c] = True


def voxels_inside_capsules_reference(
    p0: np.ndarray,
    p1: np.ndarray,
    radius_m: np.ndarray,
    origin: np.ndarray,
    voxel_m: float,
    n: int,
    grow_m: float,
    below_m: float,
    out: np.ndarray,
) -> None:
    """numpy reference of voxels_inside_capsules: every voxel of the grid."""
    idx = np.indices((n, n, n)).reshape(3, -1).T
    centres = origin + (idx + 0.5) * voxel_m
    b = idx[capsule_gaps_m_reference(p0, p1, radius_m, centres) < below_m]
    out[b[:, 0], b[:, 1], b[:, 2]] = True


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
