"""Compiled sums of the C-force over obstacle cells (numba, cached on disk).

Each loop does the numpy expression it replaced in the same order, so results are bit for
bit the same: a row's squared norm sums its joints in order; a sum over cells along axis 0
adds the rows in order to +0.0 (numpy's add.reduce over a non-contiguous axis); the sum of a
1-D array is +0.0 plus numpy's pairwise sum (blocks of eight partial sums); a mean is that
sum over the count. Shapes: q (N,), cells (K, N), N < 8 joints (from 8 terms on, numpy sums a
row pairwise too).
"""

from __future__ import annotations

import numpy as np

from ..compiled import compiled

_BLOCK = 128  # numpy's PW_BLOCKSIZE


@compiled
def _block_sum(a: np.ndarray, start: int, n: int) -> float:
    """numpy's pairwise sum of a block of n <= 128 values: eight partial sums."""
    if n < 8:
        res = 0.0
        for i in range(start, start + n):
            res += a[i]
        return res
    r = a[start : start + 8].copy()
    i = 8
    while i < n - (n % 8):
        for j in range(8):
            r[j] += a[start + i + j]
        i += 8
    res = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]))
    while i < n:
        res += a[start + i]
        i += 1
    return res


@compiled
def _pairwise_sum(a: np.ndarray, start: int, n: int) -> float:
    """numpy's pairwise sum of a[start:start + n]: blocks of at most 128, halves (rounded
    down to a multiple of 8) added left + right. Iterative (numba's cache and recursion
    do not mix)."""
    starts, sizes, stage = np.empty(64, np.int64), np.empty(64, np.int64), np.empty(64, np.int64)
    values = np.empty(64)
    top, n_values = 0, 0
    starts[0], sizes[0], stage[0] = start, n, 0
    while top >= 0:
        s, m = starts[top], sizes[top]
        half = m // 2 - (m // 2) % 8
        if m <= _BLOCK:
            values[n_values] = _block_sum(a, s, m)
            n_values += 1
            top -= 1
        elif stage[top] == 0:  # the left half first
            stage[top] = 1
            top += 1
            starts[top], sizes[top], stage[top] = s, half, 0
        elif stage[top] == 1:  # then the right half
            stage[top] = 2
            top += 1
            starts[top], sizes[top], stage[top] = s + half, m - half, 0
        else:  # both done: left + right
            n_values -= 1
            values[n_values - 1] = values[n_values - 1] + values[n_values]
            top -= 1
    return values[0]


@compiled
def _distances(q: np.ndarray, cells: np.ndarray) -> np.ndarray:
    """|q - c_i| (K,): each row's squares summed in joint order, then the square root."""
    out = np.empty(cells.shape[0])
    for i in range(cells.shape[0]):
        s = 0.0
        for j in range(q.shape[0]):
            x = q[j] - cells[i, j]
            s = x * x if j == 0 else s + x * x
        out[i] = np.sqrt(s)
    return out


@compiled
def cells_near(q: np.ndarray, cells: np.ndarray, radius_rad: float) -> np.ndarray:
    """The cells (M, N) closer to q than radius_rad, in order."""
    return cells[_distances(q, cells) < radius_rad]


@compiled
def influence_sum(
    q: np.ndarray, cells: np.ndarray, radius_rad: float, min_distance_rad: float, inv_radius_sq: float, unsigned: bool
) -> np.ndarray:
    """sum_i f(d_i) u_i (N,) over the cells within radius_rad of q, u_i = (q - c_i) / d_i
    (|q - c_i| / d_i if unsigned), f(d) = 1 / max(d, min)^2 - inv_radius_sq; zeros if none."""
    n = q.shape[0]
    d = _distances(q, cells)
    out = np.zeros(n)  # numpy's sums start from +0.0 (which a sum of -0.0 terms shows)
    for i in range(cells.shape[0]):
        if not d[i] < radius_rad:
            continue
        d_in = max(d[i], min_distance_rad)
        f = 1.0 / (d_in * d_in) - inv_radius_sq
        d_safe = max(d[i], 1e-12)
        for j in range(n):
            diff = q[j] - cells[i, j]
            out[j] += f * ((np.abs(diff) if unsigned else diff) / d_safe)
    return out


@compiled
def mean_direction_and_distance(q: np.ndarray, cells: np.ndarray) -> tuple[np.ndarray, float]:
    """Mean of the unit vectors (q - c_i) / max(d_i, 1e-12) (N,) and mean distance d_i (rad)
    over the cells (K >= 1)."""
    n, k = q.shape[0], cells.shape[0]
    d = _distances(q, cells)
    total = np.zeros(n)
    for i in range(k):
        d_safe = max(d[i], 1e-12)
        for j in range(n):
            total[j] += (q[j] - cells[i, j]) / d_safe
    return total / k, (0.0 + _pairwise_sum(d, 0, k)) / k


@compiled
def mean_distance(q: np.ndarray, cells: np.ndarray) -> float:
    """Mean distance (rad) from q to the cells (K >= 1)."""
    d = _distances(q, cells)
    return (0.0 + _pairwise_sum(d, 0, d.shape[0])) / d.shape[0]
