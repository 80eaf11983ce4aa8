"""The antagonistic VSA: the allocation model, and its physics measured in pybullet."""

import numpy as np
import pybullet as pb
import pytest

from softarm_env.config import EnvConfig
from softarm_env.robot import ArmBody, VSABank
from softarm_env.sim import PhysicsClient

CFG = EnvConfig()


def test_allocation_roundtrip_and_saturation():
    vsa = VSABank(CFG.arm.joints)
    q = np.array([0.2, 0.9, -0.4])
    tau = np.array([1.0, 2.0, -0.5])
    sigma = 0.7 * vsa.max_stiffness_nm_per_rad
    alloc = vsa.allocate(tau, sigma, q)
    assert not alloc.torque_saturated.any() and not alloc.stiffness_saturated.any()
    assert np.all(alloc.p1_cmd_pa >= 0) and np.all(alloc.p2_cmd_pa <= vsa.max_pressure_pa)
    vsa.p1_pa[:], vsa.p2_pa[:] = alloc.p1_cmd_pa, alloc.p2_cmd_pa
    np.testing.assert_allclose(vsa.torque(q, np.zeros(3)), tau, atol=1e-9)
    np.testing.assert_allclose(vsa.stiffness_nm_per_rad, sigma)
    # an infeasible torque saturates, is reported, and stays at the range's edge
    big = vsa.allocate(np.array([100.0, 0.0, 0.0]), sigma, q)
    assert big.torque_saturated[0] and not big.torque_saturated[1:].any()
    lo, hi = vsa.torque_range_nm(sigma / vsa.stiffness_gain, q)
    assert big.torque_nm[0] == pytest.approx(hi[0])
    over = vsa.allocate(tau, 2.0 * vsa.max_stiffness_nm_per_rad, q)
    assert over.stiffness_saturated.all()
    np.testing.assert_allclose(over.stiffness_nm_per_rad, vsa.max_stiffness_nm_per_rad)


def test_pressure_lag_is_first_order():
    vsa = VSABank(CFG.arm.joints)
    vsa.p1_cmd_pa[:] = 1e5
    dt = 1e-3
    factor = vsa.lag_factor(dt)
    steps = int(round(CFG.arm.joints[0].pressure_time_constant_s / dt))
    for _ in range(steps):
        vsa.step_pressures(factor)
    np.testing.assert_allclose(vsa.p1_pa, 1e5 * (1 - np.exp(-1)), rtol=1e-6)


def test_planned_substeps_match_stepwise_model():
    a, b = VSABank(CFG.arm.joints), VSABank(CFG.arm.joints)
    q, qdot = np.array([0.1, 0.7, -0.3]), np.array([0.5, -0.2, 0.1])
    for bank in (a, b):
        bank.reset(0.5, q)
        bank.command(bank.allocate(np.array([1.0, 3.0, -1.0]), 0.9 * bank.max_stiffness_nm_per_rad, q))
    lag = a.lag_factor(1e-3)
    b.plan_substeps(10, lag)
    for k in range(10):
        a.step_pressures(lag)
        np.testing.assert_allclose(b.substep_torque(k, q.tolist(), qdot.tolist()), a.torque(q, qdot), rtol=1e-9)
    np.testing.assert_allclose(b.p1_pa, a.p1_pa, rtol=1e-12)
    np.testing.assert_allclose(b.p2_pa, a.p2_pa, rtol=1e-12)


class Rig:
    """The arm in zero gravity with its VSA, stepped with an optional external load."""

    def __init__(self):
        self.sim = PhysicsClient(CFG.sim.physics_dt_s, 0.0, CFG.sim.solver_iterations)
        self.arm = ArmBody(self.sim, CFG.arm, CFG.sim.lateral_friction)
        self.vsa = VSABank(CFG.arm.joints)
        self.lag = self.vsa.lag_factor(CFG.sim.physics_dt_s)

    def run(self, seconds, load=None):
        q, qdot = self.arm.joint_state()
        for _ in range(int(round(seconds / CFG.sim.physics_dt_s))):
            self.vsa.step_pressures(self.lag)
            self.arm.apply_torques(self.vsa.torque(q, qdot))
            if load is not None:
                load()
            self.sim.step()
            q, qdot = self.arm.joint_state()
        return q, qdot


@pytest.fixture
def rig():
    r = Rig()
    yield r
    r.sim.close()


def _measured_pitch_stiffness(rig, fraction):
    """A known pure torque about the pitch axis on the forearm deflects elbow and shoulder
    by tau / stiffness (both joints carry the couple); returns (measured, model) (2,)."""
    q0 = rig.vsa.neutral_angle_rad.copy()
    rig.arm.reset(q0)
    rig.vsa.reset(fraction, q0)
    tau_ext = 0.5
    forearm = rig.arm.joint_indices[2]

    def load():  # pitch axis is world -y at zero yaw; +q raises
        rig.sim.client.applyExternalTorque(rig.arm.body_id, forearm, [0.0, -tau_ext, 0.0], pb.WORLD_FRAME)

    q, qdot = rig.run(8.0, load)
    assert np.abs(qdot).max() < 1e-2, "not settled"
    measured = tau_ext / (q - q0)[1:]
    model = rig.vsa.stiffness_nm_per_rad[1:]
    assert abs(q[0] - q0[0]) < 1e-4  # the yaw joint carries none of it
    return measured, model


@pytest.mark.slow
def test_static_deflection_gives_model_stiffness_growing_with_pressure(rig):
    measured = []
    for fraction in (0.3, 0.68, 1.0):
        m, model = _measured_pitch_stiffness(rig, fraction)
        np.testing.assert_allclose(m, model, rtol=0.10)
        measured.append(m)
    assert np.all(np.diff(np.array(measured), axis=0) > 0)


def _elbow_torque_against_wall(rig, fraction):
    """Push the forearm with its largest torque into a fixed sphere, the upper arm clamped
    to the world; return (elbow torque from the contact force, model torque at the
    measured q)."""
    q0 = rig.vsa.neutral_angle_rad.copy()
    rig.arm.reset(q0)
    upper = rig.arm.joint_indices[1]
    com = rig.sim.client.getLinkState(rig.arm.body_id, upper)
    clamp = rig.sim.client.createConstraint(
        rig.arm.body_id, upper, -1, -1, pb.JOINT_FIXED, [0, 0, 0], [0, 0, 0], com[0], childFrameOrientation=com[1]
    )
    rig.sim.client.changeConstraint(clamp, maxForce=1e5)
    elbow = rig.arm.link_world_positions()[2]
    pitch = q0[1] + 0.5
    centre = elbow + 0.2 * np.array([np.cos(pitch), 0.0, np.sin(pitch)])
    shape = rig.sim.client.createCollisionShape(pb.GEOM_SPHERE, radius=0.03)
    wall = rig.sim.client.createMultiBody(0.0, shape, basePosition=centre.tolist())
    rig.vsa.reset(1.0, q0)
    sigma = fraction * rig.vsa.max_stiffness_nm_per_rad
    rig.vsa.command(rig.vsa.allocate(np.array([0.0, 0.0, 1e3]), sigma, q0))
    q, _ = rig.run(4.0)
    pts = rig.sim.client.getContactPoints(bodyA=rig.arm.body_id, bodyB=wall)
    assert pts, "the forearm never reached the wall"
    elbow = rig.arm.link_world_positions()[2]
    axis = np.array([0.0, -1.0, 0.0])
    tau_contact = sum(np.cross(np.array(c[5]) - elbow, c[9] * np.array(c[7])) @ axis for c in pts)
    lo, hi = rig.vsa.torque_range_nm(sigma / rig.vsa.stiffness_gain, q)
    model = hi[2]
    rig.sim.client.removeBody(wall)
    rig.sim.client.removeConstraint(clamp)
    return -tau_contact, model


def test_largest_torque_shrinks_with_total_pressure(rig):
    measured = []
    for fraction in (1.0, 0.68, 0.3):
        tau, model = _elbow_torque_against_wall(rig, fraction)
        assert tau == pytest.approx(model, rel=0.10)
        measured.append(tau)
    assert measured[0] > measured[1] > measured[2] > 0
