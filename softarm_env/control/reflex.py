"""The contact reflex: for a short hold after each step with contact, a torque along the
felt external torque, so that the arm yields to what it touches instead of pressing on.

The env feeds it the joint torques of the contact forces (an ideal external-torque sensor:
`ArmBody.external_torque_nm`; on the real arm a momentum observer or the VSA's deflection
estimates it). A residual action scales the torque (`controller.residual_reflex_gain`).
"""

from __future__ import annotations

import math

import numpy as np

from ..names import N_JOINTS


class ContactReflex:
    """The last felt external torque (3,) N*m, held for hold_s (s) after the last control
    step of dt_s with contact (in whole steps), zero otherwise."""

    def __init__(self, hold_s: float, dt_s: float) -> None:
        if not (math.isfinite(hold_s) and hold_s >= 0) or not (math.isfinite(dt_s) and dt_s > 0):
            raise ValueError(f"ContactReflex needs a finite hold_s >= 0 and dt_s > 0; got {hold_s}, {dt_s}")
        self.hold_s, self.dt_s = float(hold_s), float(dt_s)
        self.reset()

    def reset(self) -> None:
        self._felt_nm, self._since_s = np.zeros(N_JOINTS), math.inf

    def update(self, in_contact: bool, felt_nm: np.ndarray | None = None) -> None:
        """One control step later. in_contact: whether the arm touched anything during it;
        then felt_nm (3,) N*m: the external torque at its end (zero if the contact broke)."""
        if in_contact:
            self._felt_nm, self._since_s = np.asarray(felt_nm, float).copy(), 0.0
        else:
            self._since_s += self.dt_s

    @property
    def torque_nm(self) -> np.ndarray:
        """The held external torque (3,) N*m while within hold_s of a contact, else zeros."""
        return self._felt_nm if self._since_s < self.hold_s - 1e-9 else np.zeros(N_JOINTS)
