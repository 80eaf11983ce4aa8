"""A driven body (PhysicsClient.create_driven_body): it hits a rigid wall with its momentum
(more than its drive's force), then presses with its drive's force limit, whatever the physics
step (pybullet's limit is an impulse per step: set again at each step change)."""

import numpy as np
import pybullet as pb

from softarm_env.sim import PhysicsClient, Primitive

MASS_KG, LIMIT_N, STIFFNESS_N_PER_M, DAMPING_NS_PER_M, SPEED_M_PER_S = 0.6, 112.0, 75e3, 100.0, 1.5  # the hand's


def _push_into_wall(steps_s: list[tuple[float, float]]) -> list[np.ndarray]:
    """A capsule driven along +x at SPEED into a static box; per (step s, duration s) phase, the
    contact force (N) at every step."""
    sim = PhysicsClient(steps_s[0][0], 9.81, 50)
    try:
        sim.set_constraint_erp(0.8)
        hand = Primitive("capsule", radius_m=0.04, length_m=0.1)
        body = sim.create_driven_body(
            hand, [0.0, 0.0, 1.0], (1, 1, 1, 1), STIFFNESS_N_PER_M, DAMPING_NS_PER_M, 0.5, MASS_KG, LIMIT_N
        )
        c = sim.client  # a rigid wall (pybullet's default contact): the hand's spring alone
        wall = c.createMultiBody(0.0, c.createCollisionShape(pb.GEOM_BOX, halfExtents=[0.05, 0.3, 0.3]), -1, [0.3, 0.0, 1.0])
        t, phases = 0.0, []
        for dt, duration in steps_s:
            sim.set_time_step(dt)
            forces = []
            for _ in range(round(duration / dt)):
                t += dt
                sim.drive_pose(body, [min(SPEED_M_PER_S * t, 0.4), 0.0, 1.0], [0.0, 0.0, 0.0, 1.0])
                sim.step()
                forces.append(sum(c[9] for c in sim.client.getContactPoints(body, wall)))
            phases.append(np.array(forces))
        return phases
    finally:
        sim.close()


def test_a_driven_hand_hits_with_its_momentum_then_presses_with_its_limit():
    (forces,) = _push_into_wall([(0.0005, 0.5)])
    # the hit's peak depends on where in a step it begins (324 or 531 N here for 0.75 mm of
    # travel per step), so only its order is checked: above the drive's limit, from the momentum
    assert forces.max() > 2.0 * LIMIT_N
    np.testing.assert_allclose(forces[-100:], LIMIT_N, rtol=0.02)  # then it presses with its limit


def test_the_drive_limit_holds_across_a_change_of_physics_step():
    coarse, fine = _push_into_wall([(0.0025, 0.5), (0.0005, 0.2)])
    np.testing.assert_allclose(coarse[-20:], LIMIT_N, rtol=0.02)
    np.testing.assert_allclose(fine[-100:], LIMIT_N, rtol=0.02)  # not 5x (the step ratio)
