"""Geometric C-obstacle for testing: pybullet closest-point queries between the arm's
moving links and the people, cell by cell (slow; never used online)."""

from __future__ import annotations

import numpy as np
import pybullet as pb

from .arm import SoftArm

MOVING_LINK_INDICES = (1, 2)  # upper arm, forearm (pybullet link index = joint index)


def geometric_distance(arm: SoftArm, obstacle_ids: list[int], cells_rad: np.ndarray,
                       max_distance_m: float) -> np.ndarray:
    """True distance (K,) in m from the moving links at each cell to the obstacles,
    capped at max_distance_m (negative = penetration). The arm state is restored."""
    cid = arm.sim.id
    q_saved, qdot_saved = arm.joint_state()
    out = np.full(len(cells_rad), max_distance_m)
    for k, q in enumerate(np.asarray(cells_rad, float)):
        for j, qj in zip(arm.joint_indices, q):
            pb.resetJointState(arm.body_id, j, float(qj), 0.0, physicsClientId=cid)
        best = max_distance_m
        for body in obstacle_ids:
            for link in MOVING_LINK_INDICES:
                pts = pb.getClosestPoints(arm.body_id, body, max_distance_m, linkIndexA=link, physicsClientId=cid)
                for p in pts:
                    best = min(best, p[8])
        out[k] = best
    arm.reset(q_saved, qdot_saved)
    return out


def geometric_cobstacle(arm: SoftArm, obstacle_ids: list[int], cells_rad: np.ndarray,
                        margin_m: float) -> np.ndarray:
    """Cells (K,) whose moving links come within margin_m of an obstacle."""
    return geometric_distance(arm, obstacle_ids, cells_rad, margin_m + 1e-3) <= margin_m
