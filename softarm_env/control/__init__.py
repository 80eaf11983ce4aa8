"""Controllers: numpy (the sums over cells compiled by numba), never pybullet or gymnasium;
inputs are joint state, models and the C-obstacle cells near q."""

from .arimoto import ArimotoController
from .baseline import BaselineController, CObstacleSource, Command, baseline_from_config
from .cforce import CForce, static_cforce
from .stiffness import PRESETS, preset, stiffness_fraction

__all__ = [
    "ArimotoController",
    "BaselineController",
    "CForce",
    "CObstacleSource",
    "Command",
    "PRESETS",
    "baseline_from_config",
    "preset",
    "static_cforce",
    "stiffness_fraction",
]
