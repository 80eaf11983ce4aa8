"""Stiffness references (method.md section 5) as fractions of the maximum stiffness; numpy.

MAX / MIN: constant. V-VST: K1 / |qdot_j| (soft when fast). CF-VST: K2 / |F_Rj| (soft
when the C-force, the risk, is high). Combined: (K1 - nu |F_Rj|) / |qdot_j|, nu the weight
given to the vision system. Every reference is clipped to [min_fraction, max_fraction].
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class StiffnessParams:
    policy: str = "cf_vst"
    max_fraction: float = 1.0
    min_fraction: float = 0.68
    k1_rad_per_s: float = 1.0     # V-VST: full stiffness below this joint speed
    k2_nm: float = 0.5            # CF-VST: full stiffness below this C-force
    nu_rad_per_s_per_nm: float = 1.0


PRESETS = {
    "max": StiffnessParams(policy="max", min_fraction=1.0),
    "min": StiffnessParams(policy="min", max_fraction=0.68, min_fraction=0.68),
    "v_vst": StiffnessParams(policy="v_vst"),
    "cf_vsta": StiffnessParams(policy="cf_vst", min_fraction=0.68),
    "cf_vstb": StiffnessParams(policy="cf_vst", min_fraction=0.30),
    "combined": StiffnessParams(policy="combined"),
}
POLICIES = ("max", "min", "v_vst", "cf_vst", "combined")


def stiffness_fraction(p: StiffnessParams, qdot: np.ndarray, cforce_nm: np.ndarray) -> np.ndarray:
    """Stiffness fraction (3,) for joint speeds qdot (rad/s) and C-force (N*m)."""
    if p.policy not in POLICIES:
        raise ValueError(f"stiffness policy {p.policy!r} is not one of {POLICIES}")
    speed = np.abs(np.asarray(qdot, float))
    force = np.abs(np.asarray(cforce_nm, float))
    with np.errstate(divide="ignore", invalid="ignore"):
        if p.policy == "max":
            ref = np.full(3, p.max_fraction)
        elif p.policy == "min":
            ref = np.full(3, p.min_fraction)
        elif p.policy == "v_vst":
            ref = np.where(speed > 0, p.k1_rad_per_s / speed, np.inf)
        elif p.policy == "cf_vst":
            ref = np.where(force > 0, p.k2_nm / force, np.inf)
        else:
            num = p.k1_rad_per_s - p.nu_rad_per_s_per_nm * force
            ref = np.where(speed > 0, num / speed, np.where(num > 0, np.inf, -np.inf))
    return np.clip(ref, p.min_fraction, p.max_fraction)
