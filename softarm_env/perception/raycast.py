"""Exact ray-capsule intersection, vectorised over configurations and pixels."""

from __future__ import annotations

import numpy as np


def _sphere_hits(m: np.ndarray, d: np.ndarray, dd: np.ndarray, r: float):
    """Rays o + t d (d: (P, 3)) against spheres, m = o - centre (C, 3): (t_in, t_out) (C, P)."""
    b = m @ d.T
    c = np.sum(m * m, axis=1, keepdims=True) - r * r
    disc = b * b - dd * c
    ok = disc >= 0.0
    s = np.sqrt(np.where(ok, disc, 0.0))
    return np.where(ok, (-b - s) / dd, np.inf), np.where(ok, (-b + s) / dd, -np.inf)


def ray_capsule_interval(origin: np.ndarray, dirs: np.ndarray, p0: np.ndarray, p1: np.ndarray,
                         radius: float) -> tuple[np.ndarray, np.ndarray]:
    """Entry and exit ray parameters (C, P) of rays origin + t dirs (P, 3) through capsules
    with segment p0 -> p1 (C, 3) and radius; +inf / -inf where a ray misses.

    A capsule is the union of a finite cylinder and two end spheres; the ray's interval
    through it runs from the smallest to the largest valid surface crossing.
    """
    o = np.asarray(origin, float)
    d = np.asarray(dirs, float)
    dd = np.sum(d * d, axis=1)[None, :]                           # (1, P)
    axis = p1 - p0
    length = np.linalg.norm(axis, axis=1, keepdims=True)          # (C, 1)
    u = axis / np.maximum(length, 1e-12)                          # (C, 3)
    m = o[None, :] - p0                                           # (C, 3)
    du = u @ d.T                                                  # (C, P)
    mu = np.sum(m * u, axis=1, keepdims=True)                     # (C, 1)
    md = m @ d.T                                                  # (C, P)
    mm = np.sum(m * m, axis=1, keepdims=True)
    a = dd - du * du
    b = md - mu * du
    c = mm - mu * mu - radius * radius
    disc = b * b - a * c
    ok = (disc >= 0.0) & (a > 1e-12)
    s = np.sqrt(np.where(ok, disc, 0.0))
    a_safe = np.where(ok, a, 1.0)
    t_lo, t_hi = (-b - s) / a_safe, (-b + s) / a_safe
    front = np.full(a.shape, np.inf)
    back = np.full(a.shape, -np.inf)
    for t in (t_lo, t_hi):
        along = (mu + t * du) / np.maximum(length, 1e-12)
        valid = ok & (along >= 0.0) & (along <= 1.0)
        front = np.where(valid, np.minimum(front, t), front)
        back = np.where(valid, np.maximum(back, t), back)
    for centre in (p0, p1):
        t_in, t_out = _sphere_hits(o[None, :] - centre, d, dd, radius)
        front = np.minimum(front, t_in)
        back = np.maximum(back, t_out)
    return front, back
