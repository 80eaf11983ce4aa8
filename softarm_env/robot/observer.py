"""External joint torque from the arm's own signals: the generalised-momentum observer (De
Luca et al., IROS 2006; Haddadin et al., IEEE T-RO 2017), and the contact sensing that the
reflex and the contact latch read, either the observer or the simulator's contact forces.

With p = M(q) qdot the arm's momentum, p' = tau + tau_ext + C(q, qdot)^T qdot - g(q), and
C^T qdot = M' qdot - C qdot, the residual
    r_k = K_O [ p_k - p_0 - sum_j (tau_j + M'_j qdot_j - n_j + r_{j-1}) dt ],
n = C qdot + g, is a first-order filter of the external torque: r' = K_O (tau_ext - r). It
needs the joint states, the torque the VSAs apply (known to the model: their pressures and
the spring law) and the arm's model, no force sensor. Here it runs at the control rate, the
VSA torque integrated over the physics substeps.
"""

from __future__ import annotations

import numpy as np

from ..names import N_JOINTS


class MomentumObserver:
    """r (3,) N*m, the estimate of the external joint torque, from one update per control step."""

    def __init__(self, gain_per_s: float) -> None:
        if not (np.isfinite(gain_per_s) and gain_per_s > 0):
            raise ValueError(f"observer gain {gain_per_s!r} must be a finite number > 0 (1/s)")
        self.gain_per_s = float(gain_per_s)
        self.reset(np.eye(N_JOINTS), np.zeros(N_JOINTS))

    def reset(self, mass_matrix: np.ndarray, qdot_rad_per_s: np.ndarray) -> None:
        """At rest or in motion, with no external torque: the momentum's start."""
        self._p0 = mass_matrix @ qdot_rad_per_s
        self._integral = np.zeros(N_JOINTS)
        self._m_prev, self._beta_prev = mass_matrix.copy(), None
        self.residual_nm = np.zeros(N_JOINTS)

    def update(
        self,
        mass_matrix: np.ndarray,
        qdot_rad_per_s: np.ndarray,
        bias_nm: np.ndarray,
        torque_impulse_nms: np.ndarray,
        dt_s: float,
    ) -> np.ndarray:
        """One control step of dt_s later: M(q) (3, 3) and qdot (3,) at its end, n = C qdot + g
        (3,) there, and the applied joint torque integrated over the step (3,) N*m*s."""
        m_dot = (mass_matrix - self._m_prev) / dt_s
        beta = m_dot @ qdot_rad_per_s - bias_nm
        beta_mean = beta if self._beta_prev is None else 0.5 * (beta + self._beta_prev)
        self._integral += torque_impulse_nms + (beta_mean + self.residual_nm) * dt_s
        self.residual_nm = self.gain_per_s * (mass_matrix @ qdot_rad_per_s - self._p0 - self._integral)
        self._m_prev, self._beta_prev = mass_matrix, beta
        return self.residual_nm


class ContactSensing:
    """What the arm feels of a control step: (in contact, external joint torque (3,) N*m).
    "contacts": the simulator's contact forces (an ideal external-torque sensor); "observer":
    the momentum observer, in contact while some |r_j| exceeds threshold_nm."""

    def __init__(self, robot, source: str, gain_per_s: float = 50.0, threshold_nm: float = 0.3) -> None:
        if source not in ("contacts", "observer"):
            raise ValueError(f"external torque source {source!r} is not 'contacts' or 'observer'")
        self.robot, self.source, self.threshold_nm = robot, source, float(threshold_nm)
        self.observer = MomentumObserver(gain_per_s) if source == "observer" else None
        # the last control step's external torque (3,) N*m as felt, below the threshold too
        # (the observer's residual; the contact forces' torque, zero without contact)
        self.torque_nm = np.zeros(N_JOINTS)

    @classmethod
    def from_config(cls, robot, controller) -> ContactSensing:
        """The sensing a ControllerConfig asks for (external_torque, observer_*)."""
        return cls(robot, controller.external_torque, controller.observer_gain_per_s, controller.observer_threshold_nm)

    def reset(self) -> None:
        self.torque_nm = np.zeros(N_JOINTS)
        if self.observer is not None:
            self.observer.reset(self.robot.mass_matrix(), self.robot.qdot)

    def feel(self, touched: bool) -> tuple[bool, np.ndarray | None]:
        """After a control step; touched: whether the simulator had any arm contact in it."""
        if self.observer is None:
            torque = self.robot.body.external_torque_nm() if touched else None
            self.torque_nm = np.zeros(N_JOINTS) if torque is None else torque.copy()
            return touched, torque
        robot = self.robot
        r = self.observer.update(
            robot.mass_matrix(), robot.qdot, robot.bias_torque_nm(), robot.torque_impulse_nms, robot.control_dt_s
        )
        self.torque_nm = r.copy()
        sensed = bool(np.any(np.abs(r) > self.threshold_nm))
        return sensed, (r.copy() if sensed else None)
