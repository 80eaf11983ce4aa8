"""Geometric C-obstacle for testing: pybullet closest-point queries between the arm's
moving links and the people, cell by cell (slow; never used online)."""

from __future__ import annotations

import numpy as np

from ..robot.kinematics import MOVING_LINK_INDICES
from ..robot.robot import ArmBody


def geometric_distance(arm: ArmBody, obstacle_ids: list[int], cells_rad: np.ndarray, max_distance_m: float) -> np.ndarray:
    """True distance (K,) in m from the moving links at each cell to the obstacles,
    capped at max_distance_m (negative = penetration). The arm state is restored."""
    sim = arm.sim
    q_saved, qdot_saved = arm.joint_state()
    out = np.full(len(cells_rad), max_distance_m)
    for k, q in enumerate(np.asarray(cells_rad, float)):
        arm.reset(q)
        out[k] = min(
            (
                sim.closest_distance_m(arm.body_id, link, body, max_distance_m)
                for body in obstacle_ids
                for link in MOVING_LINK_INDICES
            ),
            default=max_distance_m,
        )
    arm.reset(q_saved, qdot_saved)
    return out


def geometric_cobstacle(arm: ArmBody, obstacle_ids: list[int], cells_rad: np.ndarray, margin_m: float) -> np.ndarray:
    """Cells (K,) whose moving links come within margin_m of an obstacle."""
    return geometric_distance(arm, obstacle_ids, cells_rad, margin_m + 1e-3) <= margin_m
