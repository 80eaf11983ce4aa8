"""Exact ray-capsule intersection, vectorised over configurations and pixels; and when a
table of every pixel's cast may stand in for a cast of some of them."""

from __future__ import annotations

import functools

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


def rows_cast_alike(n_rays: int) -> bool:
    """Whether a cast of n_rays of a camera's rays gives each ray the bits it has in a cast
    of all of them, so that a table of every pixel may be read instead. numpy's matrix
    products (BLAS) give a row the same bits whichever other rows they compute with it on
    the BLAS builds measured, except a product of one row, which numpy computes by another
    path; whether this process's BLAS does so is checked once, on random products of the
    shapes the casts use."""
    return n_rays != 1 and _blas_rows_independent()


@functools.lru_cache(maxsize=None)
def _blas_rows_independent() -> bool:
    rng = np.random.default_rng(0)
    rays, one, vector = rng.normal(size=(4096, 3)), rng.normal(size=(1, 3)), rng.normal(size=3)
    all_rows, all_dots = one @ rays.T, rays @ vector
    for size in (2, 3, 5, 8, 17, 64, 301, 2048):
        pick = np.sort(rng.choice(len(rays), size, replace=False))
        if ((one @ rays[pick].T).tobytes() != all_rows[:, pick].tobytes()
                or (rays[pick] @ vector).tobytes() != all_dots[pick].tobytes()):
            return False
    return True
