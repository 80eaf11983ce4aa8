"""The info keys of a step that describe its commands and the actuators' state: what
`observation.info_level: minimal` leaves out (training, the suite and the cost convention
read none of them)."""

from __future__ import annotations

from typing import Any

import numpy as np

from .control import Command


def command_info(base_action: np.ndarray, command: np.ndarray, base: Command, alloc, vsa) -> dict[str, Any]:
    """Baseline command and applied command (normalised units, (6,)), the baseline's C-force,
    torque (N*m) and stiffness fraction (3,), what the allocation realised (N*m, N*m/rad,
    saturated flags (3,)), present stiffness (N*m/rad, (3,)) and muscle pressures (Pa, (2, 3))."""
    return {
        "base_action": base_action.copy(),
        "final_action": command.copy(),
        "cforce_nm": base.cforce_nm.copy(),
        "base_torque_nm": base.torque_nm.copy(),
        "base_stiffness_fraction": base.stiffness_fraction.copy(),
        "torque_command_nm": alloc.torque_nm,
        "stiffness_command_nm_per_rad": alloc.stiffness_nm_per_rad,
        "torque_saturated": alloc.torque_saturated,
        "stiffness_nm_per_rad": vsa.stiffness_nm_per_rad.copy(),
        "pressures_pa": np.stack([vsa.p1_pa, vsa.p2_pa]),
    }
