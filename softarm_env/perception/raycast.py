"""Exact ray-capsule intersection, vectorised over configurations and pixels; and when a
table of every pixel's cast may stand in for a cast of some of them."""

from __future__ import annotations

import functools

import numpy as np

from .kernels import capsule_axes, capsule_intervals


def ray_capsule_interval(
    origin: np.ndarray, dirs: np.ndarray, p0: np.ndarray, p1: np.ndarray, radius: float
) -> tuple[np.ndarray, np.ndarray]:
    """Entry and exit ray parameters (C, P) of rays origin + t dirs (P, 3) through capsules
    with segment p0 -> p1 (C, 3) and radius; +inf / -inf where a ray misses.

    A capsule is the union of a finite cylinder and two end spheres; the ray's interval
    through it runs from the smallest to the largest valid surface crossing. The dot
    products are numpy's (BLAS); the per-ray work is a compiled loop (perception.kernels).
    """
    d = np.ascontiguousarray(dirs, dtype=np.float64)
    u, m, m1, mu, mm, mm1, length = capsule_axes(
        np.asarray(origin, dtype=np.float64),
        np.ascontiguousarray(p0, dtype=np.float64),
        np.ascontiguousarray(p1, dtype=np.float64),
    )
    return capsule_intervals(d, u @ d.T, m @ d.T, m1 @ d.T, mu, mm, mm1, length, float(radius))


def rows_cast_alike(n_rays: int) -> bool:
    """Whether a cast of n_rays of a camera's rays gives each ray the bits it has in a cast
    of all of them, so that a table of every pixel may be read instead. numpy's matrix
    products (BLAS) give a row the same bits whichever other rows they compute with it on
    the BLAS builds measured, except a product of one row, which numpy computes by another
    path; whether this process's BLAS does so is checked once, on random products of the
    shapes the casts use."""
    return n_rays != 1 and _blas_rows_independent()


@functools.cache
def _blas_rows_independent() -> bool:
    rng = np.random.default_rng(0)
    rays, one, vector = rng.normal(size=(4096, 3)), rng.normal(size=(1, 3)), rng.normal(size=3)
    all_rows, all_dots = one @ rays.T, rays @ vector
    for size in (2, 3, 5, 8, 17, 64, 301, 2048):
        pick = np.sort(rng.choice(len(rays), size, replace=False))
        if (one @ rays[pick].T).tobytes() != all_rows[:, pick].tobytes() or (rays[pick] @ vector).tobytes() != all_dots[
            pick
        ].tobytes():
            return False
    return True
