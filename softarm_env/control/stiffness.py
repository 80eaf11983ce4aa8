"""Stiffness references (method.md section 5) as fractions of the maximum stiffness; numpy.

MAX / MIN: constant. V-VST: K1 / |qdot_j| (soft when fast). CF-VST: K2 / |F_Rj| (soft
when the C-force, the risk, is high). Combined: (K1 - nu |F_Rj|) / |qdot_j|, nu the weight
given to the vision system. Every reference is clipped to [min_fraction, max_fraction].
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ..config import StiffnessConfig, replace
from ..names import STIFFNESS_POLICIES, STIFFNESS_PRESETS

# The paper's methods (Table I): MAX 100 %, MIN 68 %, V-VST and CF-VSTa 100-68 %, CF-VSTb 100-30 %.
PRESETS: dict[str, StiffnessConfig] = {
    "max": StiffnessConfig(policy="max", max_fraction=1.0, min_fraction=1.0),
    "min": StiffnessConfig(policy="min", max_fraction=0.68, min_fraction=0.68),
    "v_vst": StiffnessConfig(policy="v_vst", max_fraction=1.0, min_fraction=0.68),
    "cf_vsta": StiffnessConfig(policy="cf_vst", max_fraction=1.0, min_fraction=0.68),
    "cf_vstb": StiffnessConfig(policy="cf_vst", max_fraction=1.0, min_fraction=0.30),
    "combined": StiffnessConfig(policy="combined", max_fraction=1.0, min_fraction=0.30),
}
assert tuple(PRESETS) == STIFFNESS_PRESETS


def preset(name: str, **changes) -> StiffnessConfig:
    """A named preset (keys of PRESETS), optionally with some fields changed."""
    if name not in PRESETS:
        raise ValueError(f"stiffness preset {name!r} is not one of {list(PRESETS)}")
    return replace(PRESETS[name], **changes)


def preset_fields(name: str) -> dict:
    """What a preset sets (policy and fraction range), as config overrides of
    controller.stiffness: the gains K1, K2, nu stay those of the config."""
    p = preset(name)
    return {"policy": p.policy, "max_fraction": p.max_fraction, "min_fraction": p.min_fraction}


Law = Callable[[StiffnessConfig, np.ndarray, np.ndarray], np.ndarray]


def _combined(p: StiffnessConfig, speed: np.ndarray, force: np.ndarray) -> np.ndarray:
    num = p.k1_rad_per_s - p.nu_rad_per_s_per_nm * force
    return np.where(speed > 0, num / speed, np.where(num > 0, np.inf, -np.inf))


# policy -> unclipped reference (N,) from joint speeds |qdot| (rad/s) and C-force |F_R| (N*m)
LAWS: dict[str, Law] = {
    "max": lambda p, speed, force: np.full(speed.shape, p.max_fraction),
    "min": lambda p, speed, force: np.full(speed.shape, p.min_fraction),
    "v_vst": lambda p, speed, force: np.where(speed > 0, p.k1_rad_per_s / speed, np.inf),
    "cf_vst": lambda p, speed, force: np.where(force > 0, p.k2_nm / force, np.inf),
    "combined": _combined,
}
assert tuple(LAWS) == STIFFNESS_POLICIES


def stiffness_fraction(p: StiffnessConfig, qdot: np.ndarray, cforce_nm: np.ndarray) -> np.ndarray:
    """Stiffness fraction (N,) for joint speeds qdot (N,) in rad/s and C-force (N,) in N*m."""
    speed = np.abs(np.asarray(qdot, float))
    force = np.abs(np.asarray(cforce_nm, float))
    with np.errstate(divide="ignore", invalid="ignore"):
        ref = LAWS[p.policy](p, speed, force)
    return np.clip(ref, p.min_fraction, p.max_fraction)
