"""Arimoto free-motion controller: joint PD plus gravity compensation."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

GravityModel = Callable[[np.ndarray], np.ndarray]


class ArimotoController:
    """tau = Kp sat(q_target - q) - Kd qdot + g(q)   [N*m], all arrays of shape (3,).

    sat clips each error to +-max_error_rad; 0 disables the clipping.
    """

    def __init__(
        self,
        kp_nm_per_rad: np.ndarray,
        kd_nms_per_rad: np.ndarray,
        gravity_torque: GravityModel | None = None,
        max_error_rad: float = 0.0,
    ) -> None:
        self.kp = np.asarray(kp_nm_per_rad, dtype=float)
        self.kd = np.asarray(kd_nms_per_rad, dtype=float)
        self.gravity_torque = gravity_torque
        self.max_error_rad = float(max_error_rad)

    def torque(self, q: np.ndarray, qdot: np.ndarray, q_target: np.ndarray, kp_scale: np.ndarray | float = 1.0) -> np.ndarray:
        """Torque (3,) in N*m; kp_scale (3,) or scalar multiplies Kp."""
        error = q_target - q
        if self.max_error_rad > 0:
            error = np.clip(error, -self.max_error_rad, self.max_error_rad)
        tau = self.kp * kp_scale * error - self.kd * qdot
        if self.gravity_torque is not None:
            tau = tau + self.gravity_torque(q)
        return tau
