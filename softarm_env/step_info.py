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


SUMMED_KEYS = ("impulse_ns", "cost", "reward_progress", "reward_success", "reward_impact", "reward_time")
MAX_KEYS = ("peak_contact_force_n",)
MAX_BY_PART_KEYS = ("peak_force_by_part_n", "force_limit_ratio_by_part")


def merge_step_infos(earlier: dict[str, Any], later: dict[str, Any]) -> dict[str, Any]:
    """The info of two consecutive control steps as one decision's: impulse, cost and reward
    terms summed, peak forces (also per body part) the maximum, every other key the later
    step's (success and the episode's end are where they happened: the decision stops there)."""
    out = dict(later)
    for key in SUMMED_KEYS:
        out[key] = earlier[key] + later[key]
    for key in MAX_KEYS:
        out[key] = max(earlier[key], later[key])
    for key in MAX_BY_PART_KEYS:
        out[key] = {p: max(earlier[key].get(p, 0.0), later[key].get(p, 0.0)) for p in {**earlier[key], **later[key]}}
    return out


def episode_end_info(truncation_reason: str | None, episode_impact, withdrawals: int, latched: bool) -> dict[str, Any]:
    """The info keys of an episode's last step: why it was cut short (if it was), the
    episode's impact figures, the people's withdrawals and whether the contact latch held."""
    info: dict[str, Any] = {"truncation_reason": truncation_reason} if truncation_reason is not None else {}
    return info | {"episode_impact": episode_impact.as_dict(), "people_withdrawals": withdrawals, "contact_latched": latched}
