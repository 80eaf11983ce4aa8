"""Antagonistic McKibben variable-stiffness actuators, one pair per joint; pure numpy.

Per joint (method.md section 2):

    torque    = A (p1 - p2) - k (p1 + p2) (q - q0) - c qdot     [N*m]
    stiffness = k (p1 + p2)                                      [N*m/rad]

with A = r (a - b e0) and k = r^2 b / L from the muscle model, pressures p1, p2 in
[0, p_max] following their commands through a first-order lag of time constant T.
The usable total pressure is [0, p_max]: there the pressure difference can span
[-P_t, P_t], so the torque range grows with total pressure (and hence with stiffness);
above p_max a muscle would saturate and the range shrink again, so it is never commanded.
"Maximum stiffness" (fraction 1.0) is k * p_max.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..config import JointConfig


@dataclass(frozen=True)
class Allocation:
    """Pressure commands for a desired (torque, stiffness) and what could not be met."""

    p1_cmd_pa: np.ndarray  # (3,)
    p2_cmd_pa: np.ndarray  # (3,)
    torque_nm: np.ndarray  # (3,) torque the commands give at the q used
    stiffness_nm_per_rad: np.ndarray  # (3,)
    torque_saturated: np.ndarray  # (3,) bool: desired torque outside the feasible range
    stiffness_saturated: np.ndarray  # (3,) bool: desired stiffness outside [0, max]


class VSABank:
    """The three joints' muscle pairs: allocation, pressure dynamics and torque."""

    def __init__(self, joints: Sequence[JointConfig]) -> None:
        self.torque_gain = np.array([j.torque_gain_m3 for j in joints])
        self.stiffness_gain = np.array([j.stiffness_gain_m3 for j in joints])
        self.max_pressure_pa = np.array([j.max_pressure_pa for j in joints])
        self.neutral_angle_rad = np.array([j.neutral_angle_rad for j in joints])
        self.time_constant_s = np.array([j.pressure_time_constant_s for j in joints])
        self.damping_nms_per_rad = np.array([j.viscous_damping_nms_per_rad for j in joints])
        self.max_stiffness_nm_per_rad = self.stiffness_gain * self.max_pressure_pa
        self.max_torque_nm = self.torque_gain * self.max_pressure_pa
        n = len(joints)
        self.p1_pa = np.zeros(n)
        self.p2_pa = np.zeros(n)
        self.p1_cmd_pa = np.zeros(n)
        self.p2_cmd_pa = np.zeros(n)
        # the next control step's substeps, planned by plan_substeps (lists of per-joint floats)
        self._drive: list[list[float]] = []
        self._spring: list[list[float]] = []
        self._q0 = self.neutral_angle_rad.tolist()
        self._c = self.damping_nms_per_rad.tolist()

    # ------------------------------------------------------------------ state
    def reset(self, stiffness_fraction: np.ndarray | float, q: np.ndarray, torque_nm: np.ndarray | float = 0.0) -> None:
        """Set pressures (and commands) at once to give `torque_nm` and the stiffness."""
        alloc = self.allocate(torque_nm, np.asarray(stiffness_fraction) * self.max_stiffness_nm_per_rad, q)
        self.p1_pa[:] = self.p1_cmd_pa[:] = alloc.p1_cmd_pa
        self.p2_pa[:] = self.p2_cmd_pa[:] = alloc.p2_cmd_pa

    def command(self, alloc: Allocation) -> None:
        self.p1_cmd_pa[:] = alloc.p1_cmd_pa
        self.p2_cmd_pa[:] = alloc.p2_cmd_pa

    def lag_factor(self, dt_s: float) -> np.ndarray:
        """Exact first-order-lag step factor 1 - exp(-dt/T) for a step of dt_s."""
        return 1.0 - np.exp(-dt_s / self.time_constant_s)

    def step_pressures(self, lag_factor: np.ndarray) -> None:
        """Advance pressures one physics step towards their commands."""
        self.p1_pa += lag_factor * (self.p1_cmd_pa - self.p1_pa)
        self.p2_pa += lag_factor * (self.p2_cmd_pa - self.p2_pa)

    def plan_substeps(self, n_steps: int, lag_factor: np.ndarray) -> None:
        """Pressures after each of the next n_steps physics steps, in closed form (the lag
        is linear), prepared for `substep_torque`; the state jumps to the last of them.

        Same model as `step_pressures` + `torque`, vectorised over the steps so that the
        physics loop does only scalar work per step."""
        decay = (1.0 - lag_factor)[None, :] ** np.arange(1, n_steps + 1)[:, None]  # (n, 3)
        p1 = self.p1_cmd_pa + (self.p1_pa - self.p1_cmd_pa) * decay
        p2 = self.p2_cmd_pa + (self.p2_pa - self.p2_cmd_pa) * decay
        self._drive = (self.torque_gain * (p1 - p2)).tolist()
        self._spring = (self.stiffness_gain * (p1 + p2)).tolist()
        self.p1_pa[:] = p1[-1]
        self.p2_pa[:] = p2[-1]

    def substep_torque(self, k: int, q: list[float], qdot: list[float]) -> list[float]:
        """Torque (3 floats, N*m) during planned step k at angles q, speeds qdot."""
        d, s, q0, c = self._drive[k], self._spring[k], self._q0, self._c
        return [
            d[0] - s[0] * (q[0] - q0[0]) - c[0] * qdot[0],
            d[1] - s[1] * (q[1] - q0[1]) - c[1] * qdot[1],
            d[2] - s[2] * (q[2] - q0[2]) - c[2] * qdot[2],
        ]

    # ------------------------------------------------------------------ model
    def torque(self, q: np.ndarray, qdot: np.ndarray) -> np.ndarray:
        """Joint torque (3,) in N*m from the present pressures at angles q, speeds qdot."""
        total = self.p1_pa + self.p2_pa
        return (
            self.torque_gain * (self.p1_pa - self.p2_pa)
            - self.stiffness_gain * total * (q - self.neutral_angle_rad)
            - self.damping_nms_per_rad * qdot
        )

    @property
    def stiffness_nm_per_rad(self) -> np.ndarray:
        return self.stiffness_gain * (self.p1_pa + self.p2_pa)

    @property
    def stiffness_fraction(self) -> np.ndarray:
        return self.stiffness_nm_per_rad / self.max_stiffness_nm_per_rad

    def torque_range_nm(self, total_pressure_pa: np.ndarray, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(lowest, highest) static torque (3,) reachable at total pressure P_t and angle q."""
        total = np.clip(total_pressure_pa, 0.0, self.max_pressure_pa)
        spring = self.stiffness_gain * total * (np.asarray(q) - self.neutral_angle_rad)
        span = self.torque_gain * total
        return -span - spring, span - spring

    def allocate(self, torque_nm: np.ndarray | float, stiffness_nm_per_rad: np.ndarray | float, q: np.ndarray) -> Allocation:
        """Pressures that give `torque_nm` at angle q with the stiffness asked for.

        Stiffness has priority: it is clipped to [0, max] first, then the torque is
        saturated to the range that total pressure allows.
        """
        sigma = np.broadcast_to(np.asarray(stiffness_nm_per_rad, dtype=float), self.torque_gain.shape)
        tau = np.broadcast_to(np.asarray(torque_nm, dtype=float), self.torque_gain.shape)
        sigma_ok = np.clip(sigma, 0.0, self.max_stiffness_nm_per_rad)
        total = sigma_ok / self.stiffness_gain
        diff_needed = (tau + sigma_ok * (np.asarray(q) - self.neutral_angle_rad)) / self.torque_gain
        diff = np.clip(diff_needed, -total, total)
        tau_ok = self.torque_gain * diff - sigma_ok * (np.asarray(q) - self.neutral_angle_rad)
        return Allocation(
            p1_cmd_pa=0.5 * (total + diff),
            p2_cmd_pa=0.5 * (total - diff),
            torque_nm=tau_ok,
            stiffness_nm_per_rad=sigma_ok,
            torque_saturated=np.abs(diff_needed - diff) > 1e-9 * self.max_pressure_pa,
            stiffness_saturated=np.abs(sigma - sigma_ok) > 1e-9 * self.max_stiffness_nm_per_rad,
        )
