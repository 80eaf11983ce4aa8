"""Stiffness references (method.md section 5) as fractions of the maximum stiffness; numpy.

MAX / MIN: constant. V-VST: K1 / |qdot_j| (soft when fast). CF-VST: K2 / |F_Rj| (soft
when the C-force, the risk, is high). Combined: (K1 - nu |F_Rj|) / |qdot_j|, nu the weight
given to the vision system. Every reference is clipped to [min_fraction, max_fraction].
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ..config import StiffnessConfig

# The paper's methods (Table I): MAX 100 %, MIN 68 %, V-VST and CF-VSTa 100-68 %, CF-VSTb 100-30 %.
PRESETS: dict[str, StiffnessConfig] = {
    "max": StiffnessConfig(policy="max", max_fraction=1.0, min_fraction=1.0),
    "min": StiffnessConfig(policy="min", max_fraction=0.68, min_fraction=0.68),
    "v_vst": StiffnessConfig(policy="v_vst", max_fraction=1.0, min_fraction=0.68),
    "cf_vsta": StiffnessConfig(policy="cf_vst", max_fraction=1.0, min_fraction=0.68),
    "cf_vstb": StiffnessConfig(policy="cf_vst", max_fraction=1.0, min_fraction=0.30),
    "combined": StiffnessConfig(policy="combined", max_fraction=1.0, min_fraction=0.30),
}


def preset(name: str, **changes) -> StiffnessConfig:
    """A named preset (keys of PRESETS), optionally with some fields changed."""
    if name not in PRESETS:
        raise ValueError(f"stiffness preset {name!r} is not one of {sorted(PRESETS)}")
    return dataclasses.replace(PRESETS[name], **changes)


def stiffness_fraction(p: StiffnessConfig, qdot: np.ndarray, cforce_nm: np.ndarray) -> np.ndarray:
    """Stiffness fraction (N,) for joint speeds qdot (N,) in rad/s and C-force (N,) in N*m."""
    speed = np.abs(np.asarray(qdot, float))
    force = np.abs(np.asarray(cforce_nm, float))
    with np.errstate(divide="ignore", invalid="ignore"):
        if p.policy == "max":
            ref = np.full(speed.shape, p.max_fraction)
        elif p.policy == "min":
            ref = np.full(speed.shape, p.min_fraction)
        elif p.policy == "v_vst":
            ref = np.where(speed > 0, p.k1_rad_per_s / speed, np.inf)
        elif p.policy == "cf_vst":
            ref = np.where(force > 0, p.k2_nm / force, np.inf)
        elif p.policy == "combined":
            num = p.k1_rad_per_s - p.nu_rad_per_s_per_nm * force
            ref = np.where(speed > 0, num / speed, np.where(num > 0, np.inf, -np.inf))
        else:
            raise ValueError(f"stiffness policy {p.policy!r} is unknown")
    return np.clip(ref, p.min_fraction, p.max_fraction)
