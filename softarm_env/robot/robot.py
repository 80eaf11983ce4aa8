"""The SoftArm in a pybullet world: its body, its VSA joints, and the physics substep loop.

`ArmBody` is the pybullet body (joint state in, joint torques out, contacts); velocity
motors are disabled at load, so the only joint torques are the ones applied, and pybullet
keeps a torque for one step only, so the loop re-applies it at every physics substep.
`SoftArmRobot` composes the body, the muscle pairs (`VSABank`), the kinematic model and
the pressure lag, and runs one control step as `substeps` physics steps.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from ..config import ArmConfig, SimConfig
from ..names import N_JOINTS
from ..sim import Contact, PhysicsClient
from .kinematics import ArmKinematics
from .urdf import arm_urdf
from .vsa import Allocation, VSABank

BeforeSubstep = Callable[[int], None]  # k: pose the world for substep k
ContactSink = Callable[[float, float, list[Contact]], None]  # (time s, its physics step s, contacts of that substep)


class ArmBody:
    """Joint-level access to the arm body loaded from the generated URDF."""

    def __init__(self, sim: PhysicsClient, cfg: ArmConfig, lateral_friction: float) -> None:
        self.sim = sim
        self.body_id = sim.load_urdf_text(arm_urdf(cfg))
        self.joint_indices = list(range(sim.num_joints(self.body_id)))
        sim.set_link_dynamics(
            self.body_id,
            [-1] + self.joint_indices,
            lateral_friction,
            cfg.contact_stiffness_n_per_m,
            cfg.contact_damping_ns_per_m,
        )
        sim.disable_velocity_motors(self.body_id, self.joint_indices)

    def reset(self, q_rad: np.ndarray, qdot_rad_per_s: np.ndarray | None = None) -> None:
        qdot = np.zeros(N_JOINTS) if qdot_rad_per_s is None else qdot_rad_per_s
        self.sim.reset_joint_states(self.body_id, self.joint_indices, q_rad, qdot)

    def joint_state(self) -> tuple[np.ndarray, np.ndarray]:
        """Joint angles (3,) in rad and speeds (3,) in rad/s."""
        q, qdot = self.sim.joint_states(self.body_id, self.joint_indices)
        return np.array(q), np.array(qdot)

    def joint_state_lists(self) -> tuple[list[float], list[float]]:
        """Joint angles and speeds as Python lists (the physics loop's fast path)."""
        return self.sim.joint_states(self.body_id, self.joint_indices)

    def apply_torques(self, torque_nm) -> None:
        """Joint torques (N*m, array or list) for the next physics step only."""
        forces = torque_nm.tolist() if isinstance(torque_nm, np.ndarray) else torque_nm
        self.sim.set_joint_torques(self.body_id, self.joint_indices, forces)

    def contacts(self) -> list[Contact]:
        """Contacts of the moving links from the last step."""
        return self.sim.contacts(self.body_id)

    def link_world_positions(self) -> np.ndarray:
        """Link frame origins (3, 3) in the world frame (m)."""
        return self.sim.link_world_positions(self.body_id, self.joint_indices)

    def external_torque_nm(self) -> np.ndarray:
        """The joint torques (3,) N*m of the last step's contact forces on the links (the sum
        of J^T f over the contact points, friction included): what an ideal joint-torque
        sensor minus the arm's own dynamics reads. Zero without contact."""
        torque = np.zeros(N_JOINTS)
        contacts = self.sim.contact_forces(self.body_id)
        if not contacts:
            return torque
        axes, origins = self.sim.joint_axes_world(self.body_id, self.joint_indices)
        for link, point, force in contacts:
            j = min(link + 1, N_JOINTS)  # joints 0..link move this link
            torque[:j] += np.cross(axes[:j], np.asarray(point) - origins[:j]) @ force
        return torque


class SoftArmRobot:
    """The arm body, its VSA bank and kinematics; one control step = `substeps` physics
    steps with the VSA torque re-applied at each, pressures following their commands
    through the first-order lag (closed form per control step)."""

    def __init__(self, sim: PhysicsClient, arm_cfg: ArmConfig, sim_cfg: SimConfig, holdable_torque_fraction: float) -> None:
        self.sim = sim
        self.kinematics = ArmKinematics(arm_cfg, sim_cfg.gravity_m_per_s2)
        self.vsa = VSABank(arm_cfg.joints)
        self.body = ArmBody(sim, arm_cfg, sim_cfg.lateral_friction)
        self.blowup_speed_rad_per_s = sim_cfg.blowup_joint_speed_rad_per_s
        self.holdable_torque_fraction = holdable_torque_fraction
        # (physics step s, substeps per control step, pressure lag factor): free motion, near contact
        contact_dt = sim_cfg.contact_physics_dt_s or sim_cfg.physics_dt_s
        self._timing = {
            False: (sim_cfg.physics_dt_s, sim_cfg.substeps, self.vsa.lag_factor(sim_cfg.physics_dt_s)),
            True: (contact_dt, sim_cfg.contact_substeps, self.vsa.lag_factor(contact_dt)),
        }
        self.fine = False  # whether the next control step runs at the contact step
        self.control_dt_s = sim_cfg.control_dt_s
        self.torque_impulse_nms = np.zeros(N_JOINTS)  # the applied joint torque integrated over the last control step
        self.physics_dt_s, self.substeps, self._lag = self._timing[False]
        self.q = np.zeros(N_JOINTS)
        self.qdot = np.zeros(N_JOINTS)

    def holdable(self, q: np.ndarray) -> np.ndarray:
        """Whether q (N, 3) can be held against gravity at full stiffness within the
        holdable fraction of the torque range: (N,) bool."""
        lo, hi = self.vsa.torque_range_nm(self.vsa.max_pressure_pa, q)
        g = self.kinematics.gravity_torque(q)
        m = self.holdable_torque_fraction
        return np.all((g >= m * lo) & (g <= m * hi), axis=-1)

    def reset(self, q_rad: np.ndarray) -> None:
        """Place the arm at rest at q, full stiffness, pressures holding it against gravity."""
        self.body.reset(q_rad)
        self.vsa.reset(1.0, q_rad, self.kinematics.gravity_torque(q_rad))
        self.q, self.qdot = self.body.joint_state()

    def command(self, torque_nm: np.ndarray, stiffness_nm_per_rad: np.ndarray) -> Allocation:
        """Pressure commands for the desired torque and stiffness at the present q."""
        alloc = self.vsa.allocate(torque_nm, stiffness_nm_per_rad, self.q)
        self.vsa.command(alloc)
        return alloc

    def use_contact_step(self, fine: bool) -> None:
        """Run the next control steps at the contact physics step (fine) or the free one."""
        if fine != self.fine:
            self.fine = fine
            self.physics_dt_s, self.substeps, self._lag = self._timing[fine]
            self.sim.set_time_step(self.physics_dt_s)

    def run_control_step(
        self, t0_s: float, before_substep: BeforeSubstep | None, on_contacts: ContactSink
    ) -> tuple[float, bool]:
        """Advance one control step from time t0_s; returns (time at its end in s, whether
        the physics blew up: a non-finite state or a joint faster than the blow-up speed)."""
        dt, limit = self.physics_dt_s, self.blowup_speed_rad_per_s
        q, qdot = self.q.tolist(), self.qdot.tolist()
        body, vsa, sim = self.body, self.vsa, self.sim
        vsa.plan_substeps(self.substeps, self._lag)
        t_s, blowup, i0, i1, i2 = t0_s, False, 0.0, 0.0, 0.0
        for k in range(self.substeps):
            t_s += dt
            if before_substep is not None:
                before_substep(k)
            tau = vsa.substep_torque(k, q, qdot)
            i0, i1, i2 = i0 + tau[0] * dt, i1 + tau[1] * dt, i2 + tau[2] * dt
            body.apply_torques(tau)
            sim.step()
            q, qdot = body.joint_state_lists()
            contacts = body.contacts()
            if contacts:
                on_contacts(t_s, dt, contacts)
            if not all(math.isfinite(v) and abs(v) <= limit for v in qdot) or not all(map(math.isfinite, q)):
                blowup = True
                break
        self.q, self.qdot = _finite_array(q), _finite_array(qdot)
        self.torque_impulse_nms = np.array([i0, i1, i2])
        return t_s, blowup

    def mass_matrix(self) -> np.ndarray:
        """M(q) (3, 3) in kg*m^2 at the present q (the arm's model, as the observer reads it)."""
        return self.sim.mass_matrix(self.body.body_id, self.q.tolist())

    def bias_torque_nm(self) -> np.ndarray:
        """C(q, qdot) qdot + g(q) (3,) N*m at the present state."""
        return self.sim.bias_torque_nm(self.body.body_id, self.q.tolist(), self.qdot.tolist())

    @property
    def stiffness_fraction(self) -> np.ndarray:
        return self.vsa.stiffness_fraction


def _finite_array(values: list[float]) -> np.ndarray:
    """The values as an array, NaN as 0 and +-inf as the largest finite floats (np.nan_to_num)."""
    out = np.array(values)
    return out if all(map(math.isfinite, values)) else np.nan_to_num(out)
