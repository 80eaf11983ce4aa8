"""Compiled sums of the C-force over obstacle cells (numba, cached on disk), each with the
numpy expression it computes beside it (`*_reference`, what tests/test_kernels.py checks it
against; equal to rounding, not bit for bit: the loops add in their own order).

Shapes: q (N,) in rad, cells (K, N) in rad; distances d_i = |q - c_i| (rad).
"""

from __future__ import annotations

import numpy as np

from ..compiled import compiled

MIN_DISTANCE_RAD = 1e-12  # a unit vector's denominator is floored here (a cell at q itself)


@compiled
def _distances(q: np.ndarray, cells: np.ndarray) -> np.ndarray:
    """d_i = |q - c_i| (K,)."""
    out = np.empty(cells.shape[0])
    for i in range(cells.shape[0]):
        s = 0.0
        for j in range(q.shape[0]):
            x = q[j] - cells[i, j]
            s += x * x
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
    out = np.zeros(n)
    for i in range(cells.shape[0]):
        if not d[i] < radius_rad:
            continue
        d_in = max(d[i], min_distance_rad)
        f = 1.0 / (d_in * d_in) - inv_radius_sq
        d_safe = max(d[i], MIN_DISTANCE_RAD)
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
    d_sum = 0.0
    for i in range(k):
        d_safe = max(d[i], MIN_DISTANCE_RAD)
        d_sum += d[i]
        for j in range(n):
            total[j] += (q[j] - cells[i, j]) / d_safe
    return total / k, d_sum / k


@compiled
def mean_distance(q: np.ndarray, cells: np.ndarray) -> float:
    """Mean distance (rad) from q to the cells (K >= 1)."""
    d = _distances(q, cells)
    total = 0.0
    for i in range(d.shape[0]):
        total += d[i]
    return total / d.shape[0]


# ---------------------------------------------------------------- numpy references


def _distances_reference(q: np.ndarray, cells: np.ndarray) -> np.ndarray:
    return np.sqrt(np.sum((q[None, :] - cells) ** 2, axis=1))


def cells_near_reference(q: np.ndarray, cells: np.ndarray, radius_rad: float) -> np.ndarray:
    return cells[_distances_reference(q, cells) < radius_rad]


def influence_sum_reference(
    q: np.ndarray, cells: np.ndarray, radius_rad: float, min_distance_rad: float, inv_radius_sq: float, unsigned: bool
) -> np.ndarray:
    d = _distances_reference(q, cells)
    near = d < radius_rad
    diff = q[None, :] - cells[near]
    f = 1.0 / np.maximum(d[near], min_distance_rad) ** 2 - inv_radius_sq
    u = (np.abs(diff) if unsigned else diff) / np.maximum(d[near], MIN_DISTANCE_RAD)[:, None]
    return np.sum(f[:, None] * u, axis=0) if near.any() else np.zeros_like(q)


def mean_direction_and_distance_reference(q: np.ndarray, cells: np.ndarray) -> tuple[np.ndarray, float]:
    d = _distances_reference(q, cells)
    return ((q[None, :] - cells) / np.maximum(d, MIN_DISTANCE_RAD)[:, None]).mean(axis=0), float(d.mean())


def mean_distance_reference(q: np.ndarray, cells: np.ndarray) -> float:
    return float(_distances_reference(q, cells).mean())
