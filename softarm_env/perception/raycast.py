"""Exact ray-capsule intersection, vectorised over configurations and pixels."""

from __future__ import annotations

import numpy as np

from .kernels import capsule_intervals


def ray_capsule_interval(origin: np.ndarray, dirs: np.ndarray, p0: np.ndarray, p1: np.ndarray,
                         radius: float) -> tuple[np.ndarray, np.ndarray]:
    """Entry and exit ray parameters (C, P) of rays origin + t dirs (P, 3) through capsules
    with segment p0 -> p1 (C, 3) and radius; +inf / -inf where a ray misses.

    A capsule is the union of a finite cylinder and two end spheres; the ray's interval
    through it runs from the smallest to the largest valid surface crossing. The dot
    products are numpy's (BLAS); the per-ray work is a compiled loop (perception.kernels).
    """
    o = np.asarray(origin, float)
    d = np.asarray(dirs, float)
    p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
    dd = np.sum(d * d, axis=1)                                    # (P,)
    axis = p1 - p0
    length = np.linalg.norm(axis, axis=1, keepdims=True)          # (C, 1)
    u = axis / np.maximum(length, 1e-12)                          # (C, 3)
    m = o[None, :] - p0                                           # (C, 3)
    m1 = o[None, :] - p1
    return capsule_intervals(dd, u @ d.T, m @ d.T, m1 @ d.T, np.sum(m * u, axis=1), np.sum(m * m, axis=1),
                             np.sum(m1 * m1, axis=1), np.maximum(length[:, 0], 1e-12), float(radius))
