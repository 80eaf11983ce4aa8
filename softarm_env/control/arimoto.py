"""Arimoto free-motion controller: joint PD plus gravity compensation."""

from __future__ import annotations

from typing import Callable

import numpy as np

GravityModel = Callable[[np.ndarray], np.ndarray]


class ArimotoController:
    """tau = Kp (q_target - q) - Kd qdot + g(q)   [N*m], all arrays of shape (3,)."""

    def __init__(self, kp_nm_per_rad: np.ndarray, kd_nms_per_rad: np.ndarray,
                 gravity_torque: GravityModel | None = None) -> None:
        self.kp = np.asarray(kp_nm_per_rad, dtype=float)
        self.kd = np.asarray(kd_nms_per_rad, dtype=float)
        self.gravity_torque = gravity_torque

    def torque(self, q: np.ndarray, qdot: np.ndarray, q_target: np.ndarray) -> np.ndarray:
        tau = self.kp * (q_target - q) - self.kd * qdot
        if self.gravity_torque is not None:
            tau = tau + self.gravity_torque(q)
        return tau
