"""The baseline controller: Arimoto free motion + C-force, with a stiffness law; numpy.

It takes the C-obstacle through one small interface, `CObstacleSource`, so it runs on any
source: the depth-map C-obstacle of the arm env, an analytic shape in a C-space simulation.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

from ..config import CForceConfig, StiffnessConfig
from .arimoto import ArimotoController
from .cforce import CForce
from .stiffness import stiffness_fraction


class CObstacleSource(Protocol):
    def obstacle_cells_near(self, q: np.ndarray) -> np.ndarray:
        """Centres (K, 3) in rad of the C-obstacle cells near q (within the influence radius)."""


@dataclass(frozen=True)
class Command:
    torque_nm: np.ndarray            # (3,) Arimoto + C-force
    stiffness_fraction: np.ndarray   # (3,)
    cforce_nm: np.ndarray            # (3,)


class BaselineController:
    def __init__(self, arimoto: ArimotoController, cforce: CForceConfig, stiffness: StiffnessConfig,
                 dt_s: float, cell_volume_rad3: float) -> None:
        self.arimoto = arimoto
        self.cforce = CForce(cforce, dt_s, cell_volume_rad3)
        self.stiffness = stiffness

    def reset(self) -> None:
        self.cforce.reset()

    def command(self, q: np.ndarray, qdot: np.ndarray, q_target: np.ndarray,
                obstacle_cells: np.ndarray) -> Command:
        f = self.cforce(q, qdot, obstacle_cells)
        tau = self.arimoto.torque(q, qdot, q_target) + f
        return Command(torque_nm=tau, stiffness_fraction=stiffness_fraction(self.stiffness, qdot, f), cforce_nm=f)
