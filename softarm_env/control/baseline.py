"""The baseline controller: Arimoto free motion + C-force, with a stiffness law; numpy.

It takes the C-obstacle through one small interface, `CObstacleSource`, so it runs on any
source: the depth-map C-obstacle of the arm env, an analytic shape in a C-space simulation.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

from ..config import CForceConfig, EnvConfig, StiffnessConfig
from .arimoto import ArimotoController, GravityModel
from .cforce import CForce, unsigned_cforce
from .stiffness import stiffness_fraction


class CObstacleSource(Protocol):
    def obstacle_cells_near(self, q: np.ndarray) -> np.ndarray:
        """Centres (K, 3) in rad of the C-obstacle cells near q (within the influence radius)."""


@dataclass(frozen=True)
class Command:
    torque_nm: np.ndarray  # (3,) Arimoto + C-force
    stiffness_fraction: np.ndarray  # (3,)
    cforce_nm: np.ndarray  # (3,)
    risk_nm: np.ndarray | None = None  # (3,) what the stiffness law read (StiffnessConfig.risk)


class BaselineController:
    """tau = Arimoto(q, qdot, target; Kp scaled by the stiffness fraction if asked) + F_R
    (unless cforce_in_torque is False), stiffness fraction from the stiffness law on
    (qdot, F_R)."""

    def __init__(
        self,
        arimoto: ArimotoController,
        cforce: CForceConfig,
        stiffness: StiffnessConfig,
        dt_s: float,
        cell_volume_rad3: float,
        scale_kp_with_stiffness: bool = True,
        cforce_in_torque: bool = True,
    ) -> None:
        self.arimoto = arimoto
        self.cforce = CForce(cforce, dt_s, cell_volume_rad3)
        self.stiffness = stiffness
        self.scale_kp_with_stiffness = scale_kp_with_stiffness
        self.cforce_in_torque = cforce_in_torque

    def reset(self) -> None:
        self.cforce.reset()

    def command(self, q: np.ndarray, qdot: np.ndarray, q_target: np.ndarray, obstacle_cells: np.ndarray) -> Command:
        f = self.cforce(q, qdot, obstacle_cells)
        risk = np.abs(f)
        if self.stiffness.risk == "unsigned_cforce" and self.cforce.cfg.variant != "none":
            risk = np.maximum(risk, unsigned_cforce(q, obstacle_cells, self.cforce.cfg, self.cforce.cell_volume_rad3))
        s = stiffness_fraction(self.stiffness, qdot, risk)
        tau = self.arimoto.torque(q, qdot, q_target, s if self.scale_kp_with_stiffness else 1.0)
        if self.cforce_in_torque:
            tau = tau + f
        return Command(torque_nm=tau, stiffness_fraction=s, cforce_nm=f, risk_nm=risk)

    def track(self, q: np.ndarray, qdot: np.ndarray, q_target: np.ndarray, base: Command, cforce: bool) -> np.ndarray:
        """Torque (3,) N*m of the same law toward another target: the Arimoto PD to q_target at
        base's stiffness fraction, plus base's C-force if `cforce` (and cforce_in_torque)."""
        tau = self.arimoto.torque(q, qdot, q_target, base.stiffness_fraction if self.scale_kp_with_stiffness else 1.0)
        return tau + base.cforce_nm if cforce and self.cforce_in_torque else tau


def baseline_from_config(
    cfg: EnvConfig,
    gravity_torque: GravityModel,
    dt_s: float,
    cell_volume_rad3: float,
    cforce: CForceConfig | None = None,
    stiffness: StiffnessConfig | None = None,
) -> BaselineController:
    """The baseline controller an EnvConfig describes; `cforce` / `stiffness` replace the
    configured C-force and stiffness law."""
    arimoto = ArimotoController(
        cfg.arimoto.kp_nm_per_rad,
        cfg.arimoto.kd_nms_per_rad,
        gravity_torque if cfg.arimoto.gravity_compensation else None,
        cfg.arimoto.max_error_rad,
    )
    return BaselineController(
        arimoto,
        cforce or cfg.controller.cforce,
        stiffness or cfg.controller.stiffness,
        dt_s,
        cell_volume_rad3,
        cfg.arimoto.scale_kp_with_stiffness,
        cfg.controller.cforce_in_torque,
    )
