"""The SoftArm body in a pybullet world: joint state in, joint torques out, contacts.

Default velocity motors are disabled at load, so the only joint torques are the ones
`apply_torques` sets; pybullet keeps a torque for one step only, so callers re-apply it
at every physics substep.
"""

from __future__ import annotations

import numpy as np
import pybullet as pb

from .config import ArmConfig
from .sim import PhysicsClient
from .urdf import arm_urdf


class SoftArm:
    """Joint-level access to the arm body loaded from the generated URDF."""

    def __init__(self, sim: PhysicsClient, cfg: ArmConfig) -> None:
        self.sim = sim
        self.cfg = cfg
        cid = sim.id
        self.body_id = sim.load_urdf_text(arm_urdf(cfg))
        self.joint_indices = list(range(pb.getNumJoints(self.body_id, physicsClientId=cid)))
        self.n_joints = len(self.joint_indices)
        for link in [-1] + self.joint_indices:
            kwargs = dict(linearDamping=0.0, angularDamping=0.0, lateralFriction=0.5)
            if cfg.contact_stiffness_n_per_m > 0:
                kwargs.update(contactStiffness=cfg.contact_stiffness_n_per_m,
                              contactDamping=cfg.contact_damping_ns_per_m)
            pb.changeDynamics(self.body_id, link, physicsClientId=cid, **kwargs)
        pb.setJointMotorControlArray(self.body_id, self.joint_indices, pb.VELOCITY_CONTROL,
                                     forces=[0.0] * self.n_joints, physicsClientId=cid)

    def reset(self, q_rad: np.ndarray, qdot_rad_per_s: np.ndarray | None = None) -> None:
        qdot = np.zeros(self.n_joints) if qdot_rad_per_s is None else qdot_rad_per_s
        for j, qj, vj in zip(self.joint_indices, q_rad, qdot):
            pb.resetJointState(self.body_id, j, float(qj), float(vj), physicsClientId=self.sim.id)

    def joint_state(self) -> tuple[np.ndarray, np.ndarray]:
        """Joint angles (3,) in rad and speeds (3,) in rad/s."""
        states = pb.getJointStates(self.body_id, self.joint_indices, physicsClientId=self.sim.id)
        return (np.array([s[0] for s in states]), np.array([s[1] for s in states]))

    def joint_state_lists(self) -> tuple[list[float], list[float]]:
        """Joint angles and speeds as Python lists (the physics loop's fast path)."""
        states = pb.getJointStates(self.body_id, self.joint_indices, physicsClientId=self.sim.id)
        return [s[0] for s in states], [s[1] for s in states]

    def apply_torques(self, torque_nm) -> None:
        """Joint torques (N*m, array or list) for the next physics step only."""
        forces = torque_nm.tolist() if isinstance(torque_nm, np.ndarray) else torque_nm
        pb.setJointMotorControlArray(self.body_id, self.joint_indices, pb.TORQUE_CONTROL,
                                     forces=forces, physicsClientId=self.sim.id)

    def contacts(self) -> list[tuple[int, int, int, float]]:
        """Contacts of the moving links from the last step: (other body, other link,
        arm link, normal force N)."""
        pts = pb.getContactPoints(bodyA=self.body_id, physicsClientId=self.sim.id)
        return [(c[2], c[4], c[3], c[9]) for c in pts if c[3] >= 0]

    def link_world_positions(self) -> np.ndarray:
        """Link frame origins (3, 3) in the world frame (m)."""
        states = pb.getLinkStates(self.body_id, self.joint_indices, physicsClientId=self.sim.id)
        return np.array([s[4] for s in states])
