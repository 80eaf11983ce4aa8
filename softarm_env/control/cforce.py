"""Repulsive C-forces in joint space (method.md section 4); numpy, the sums over cells compiled
(control.kernels).

Inputs are the configuration q (N,) in rad, the joint speeds, and the C-obstacle cells
near q as centres (K, N) in rad, from any source (depth maps in the 3-DOF arm env, an
analytic shape in a 2-D C-space simulation). Outputs are joint torques (N,) in N*m.

f(d) = 1/d^2 - 1/rho^2 inside the influence radius rho, 0 beyond (continuous at rho);
distances below `min_distance_rad` are clamped there to keep f finite. The sum is weighted
by the cell volume so the force does not depend on the grid resolution.
The velocity terms of MD and PD compare the present obstacle cells with the previous
ones, both seen from the *present* q, so they respond to obstacle motion only (zero for a
static one). The cells passed in should cover a little more than the influence radius
(the env's neighbourhood radius is larger by more than one step's motion).
"""

from __future__ import annotations

import numpy as np

from ..config import CForceConfig
from ..names import CFORCE_VARIANTS
from .kernels import cells_near, influence_sum, mean_direction_and_distance, mean_distance


def _cells(cells: np.ndarray, n_joints: int) -> np.ndarray:
    return np.ascontiguousarray(np.asarray(cells, dtype=np.float64).reshape(-1, n_joints))


def _weighted_sum(q: np.ndarray, cells: np.ndarray, p: CForceConfig, cell_volume_rad3: float, unsigned: bool) -> np.ndarray:
    """K_S sum_i f(d_i) u_i dV (|u_i| if unsigned) over the cells within the influence radius."""
    q = np.asarray(q, float)
    if len(cells) == 0:
        return np.zeros_like(q)
    total = influence_sum(
        q, _cells(cells, q.shape[0]), p.influence_radius_rad, p.min_distance_rad, 1.0 / p.influence_radius_rad**2, unsigned
    )
    return p.static_gain_nm_rad * cell_volume_rad3 * total


def static_cforce(q: np.ndarray, cells: np.ndarray, p: CForceConfig, cell_volume_rad3: float) -> np.ndarray:
    """F_RS(q) = K_S sum_i f(d_i) u_i dV over obstacle cells within the influence radius."""
    return _weighted_sum(q, cells, p, cell_volume_rad3, unsigned=False)


def unsigned_cforce(q: np.ndarray, cells: np.ndarray, p: CForceConfig, cell_volume_rad3: float) -> np.ndarray:
    """K_S sum_i f(d_i) |u_i| dV per joint (N*m, >= 0): the static C-force's magnitude
    without the cancellation of opposite cells, a risk measure that stays high when q is
    deep inside the C-obstacle (where F_RS from all sides cancels)."""
    return _weighted_sum(q, cells, p, cell_volume_rad3, unsigned=True)


def cluster_centres(cells: np.ndarray, link_rad: float) -> np.ndarray:
    """Centres of gravity (M, N) of clusters of cells (K, N) closer than link_rad (single link)."""
    n = len(cells)
    if n == 0:
        return np.empty((0, cells.shape[1] if cells.ndim == 2 else 3))
    adjacent = np.linalg.norm(cells[:, None] - cells[None], axis=2) <= link_rad
    label = -np.ones(n, dtype=int)
    current = 0
    for seed in range(n):
        if label[seed] >= 0:
            continue
        frontier = np.array([seed])
        label[seed] = current
        while frontier.size:
            new = np.flatnonzero(adjacent[frontier].any(axis=0) & (label < 0))
            label[new] = current
            frontier = new
        current += 1
    return np.stack([cells[label == k].mean(axis=0) for k in range(current)])


class CForce:
    """A C-force variant with the memory its velocity term needs.

    variant: "none" (no C-force), "static" (F_RS), "md" (mean distance), "pd" (derivative
    of F_RS), "cog" (cluster centres' velocities relative to the arm). dt_s is the period
    between calls (the control period).
    """

    def __init__(self, cfg: CForceConfig, dt_s: float, cell_volume_rad3: float) -> None:
        self.cfg, self.dt_s, self.cell_volume_rad3 = cfg, dt_s, cell_volume_rad3
        # variant -> velocity term (None: static part only); "none" returns before
        self._velocity_terms = {"none": None, "static": None, "md": self._md_term, "pd": self._pd_term, "cog": self._cog_term}
        assert tuple(self._velocity_terms) == CFORCE_VARIANTS
        self._previous_cells: np.ndarray | None = None

    def reset(self) -> None:
        self._previous_cells: np.ndarray | None = None

    def _static(self, q: np.ndarray, cells: np.ndarray) -> np.ndarray:
        return static_cforce(q, cells, self.cfg, self.cell_volume_rad3)

    def static_part(self, q: np.ndarray, cells: np.ndarray) -> np.ndarray:
        """F_RS at q from the obstacle cells (K, N): the C-force without its velocity term
        (zero for the "none" variant); keeps no memory."""
        q = np.asarray(q, float)
        if self.cfg.variant == "none":
            return np.zeros_like(q)
        return self._static(q, self._within(q, np.asarray(cells, float).reshape(-1, q.shape[0])))

    def __call__(self, q: np.ndarray, qdot: np.ndarray, cells: np.ndarray) -> np.ndarray:
        """C-force (3,) in N*m at q given the obstacle cells (K, 3) near q."""
        cfg = self.cfg
        q = np.asarray(q, float)
        if cfg.variant == "none":
            return np.zeros_like(q)
        raw = np.asarray(cells, float).reshape(-1, q.shape[0])
        cells = self._within(q, raw)
        force = self._static(q, cells)
        # the previous obstacle, seen from the present q: only obstacle motion counts
        velocity_term = self._velocity_terms[cfg.variant]
        if velocity_term is not None and self._previous_cells is not None:
            term = velocity_term(q, np.asarray(qdot, float), cells, self._within(q, self._previous_cells), force)
            if term is not None:
                force = force + term
        self._previous_cells = raw
        return force

    def _md_term(self, q, qdot, cells, prev, static) -> np.ndarray | None:
        """K (-d d_M / dt) V: mean distance's rate of decrease along the mean unit vector."""
        if not (len(cells) and len(prev)):
            return None
        direction, d_now = mean_direction_and_distance(q, cells)
        d_before = mean_distance(q, prev)
        return self.cfg.velocity_gain_nms_per_rad * (-(d_now - d_before) / self.dt_s) * direction

    def _pd_term(self, q, qdot, cells, prev, static) -> np.ndarray:
        """K_D (F_RS(t) - F_RS(t - dt)) / dt."""
        return self.cfg.derivative_gain_s * (static - self._static(q, prev)) / self.dt_s

    def _within(self, q: np.ndarray, cells: np.ndarray) -> np.ndarray:
        if len(cells) == 0:
            return cells
        return cells_near(q, _cells(cells, q.shape[0]), self.cfg.influence_radius_rad)

    def _cog_term(
        self, q: np.ndarray, qdot: np.ndarray, cells: np.ndarray, prev_cells: np.ndarray, static: np.ndarray
    ) -> np.ndarray:
        """K sum_i <V_i - qdot, I_i> I_i over clusters of cells (V_i from the nearest previous centre)."""
        centres = cluster_centres(cells, self.cfg.cluster_link_rad)
        prev = cluster_centres(prev_cells, self.cfg.cluster_link_rad)
        if len(prev) == 0 or len(centres) == 0:
            return np.zeros_like(q)
        # each cluster's velocity from the nearest previous centre
        nearest = prev[np.argmin(np.linalg.norm(centres[:, None] - prev[None], axis=2), axis=1)]
        rel = (centres - nearest) / self.dt_s - qdot[None, :]
        away = q - centres
        unit = away / np.maximum(np.linalg.norm(away, axis=1), 1e-12)[:, None]
        return self.cfg.velocity_gain_nms_per_rad * (np.sum(rel * unit, axis=1)[:, None] * unit).sum(axis=0)
