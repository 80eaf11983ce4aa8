"""People driven as bodies of their effective mass (people.drive.mode: force_limited): they
follow their scripts where nothing stops them, stand on nothing (no floor, no gravity sag),
and press on the arm with at most their drive's force, where kinematic people press without
bound."""

import numpy as np
import pytest

# the arm held turned away (yaw 1.2 rad) from where the scenarios' people stand
AWAY = {"task": {"start_rad": [1.2, 0.3, 0.0], "target_rad": [1.2, 0.3, 0.0], "terminate_on_success": False}}
# a held-out suite episode (random:hand_approach) in which a kinematic hand, blocked, presses on
# the baseline's arm with a constant 306 N through its joint axes for the reaction time
PRESSED_SEED = 2_000_060


def _env(make_env, mode: str, scenario: str):
    env = make_env(config={**AWAY, "people": {"scenario": scenario, "drive": {"mode": mode}}})
    env.reset(seed=0)
    return env


def _actual_and_planned(env) -> tuple[np.ndarray, np.ndarray]:
    base = env.unwrapped
    ids = base.people.body_ids
    actual = np.array([base.sim.client.getBasePositionAndOrientation(b)[0] for b in ids])
    planned = np.array([base.sim._poses[b][0] for b in ids])
    return actual, planned


def test_a_driven_person_follows_the_script_where_nothing_touches_it(make_env):
    env = _env(make_env, "force_limited", "person_pass_through")
    worst, contact = 0.0, False
    for _ in range(150):
        _, _, _, _, info = env.step(np.zeros(6, np.float32))
        contact |= info["peak_contact_force_n"] > 0.0
        actual, planned = _actual_and_planned(env)
        worst = max(worst, float(np.abs(actual - planned).max()))
    assert not contact
    assert worst < 1e-2, worst  # within 1 cm of the scripted pose (as it sets off; 1 mm once moving)


def test_a_driven_person_at_rest_stays_put(make_env):
    env = _env(make_env, "force_limited", "static_hand")
    start, _ = _actual_and_planned(env)
    for _ in range(100):
        env.step(np.zeros(6, np.float32))
    end, planned = _actual_and_planned(env)
    np.testing.assert_allclose(end, start, atol=1e-3)  # its weight held, no floor under it
    np.testing.assert_allclose(end, planned, atol=1e-3)


def _pressed_episode(make_env, mode: str) -> tuple[np.ndarray, dict[int, list[float]], object]:
    """The episode's peak contact force (N) per control step, and per person's part."""
    env = make_env(config={"task": {"time_limit_s": 8.0}, "people": {"scenario": "random", "drive": {"mode": mode}}})
    env.reset(seed=PRESSED_SEED)
    base = env.unwrapped
    forces, by_part = [], {p.body_id: [] for p in base.people.parts}
    end_step = base.impact.end_step

    def recorded_end_step():
        for body, series in by_part.items():
            series.append(base.impact.step_peak_by_body_n.get(body, 0.0))
        return end_step()

    base.impact.end_step = recorded_end_step
    while True:
        _, _, terminated, truncated, info = env.step(np.zeros(env.action_space.shape, np.float32))
        forces.append(info["peak_contact_force_n"])
        if terminated or truncated:
            return np.array(forces), {b: np.array(f) for b, f in by_part.items()}, base


def test_a_driven_hand_presses_with_at_most_its_drive_force(make_env):
    kinematic, _, _ = _pressed_episode(make_env, "kinematic")
    driven, by_part, base = _pressed_episode(make_env, "force_limited")
    steady = lambda f: float(np.median(f[f > 0.0][5:]))  # noqa: E731 (after the first steps of the hit)
    assert steady(kinematic) > 300.0  # the kinematic hand holds its pose inside the arm
    assert steady(driven) < 0.75 * steady(kinematic)
    drive, gravity = base.config.people.drive, base.sim.gravity_m_per_s2
    pressing = 0
    for part in base.people.parts:
        f = by_part[part.body_id]
        if (f > 0.0).sum() > 10:  # each part that presses for a while, against its own limit
            pressing += 1
            limit = drive.max_force_n(part.part.effective_mass_kg, gravity)
            assert steady(f) <= np.sqrt(3.0) * limit, (part.part.name, steady(f), limit)  # per axis: up to sqrt(3)
    assert pressing >= 1


def test_the_drive_force_limit_grows_with_the_parts_mass():
    from softarm_env.config import DriveConfig

    drive = DriveConfig(push_force_n=50.0, tracking_acceleration_m_per_s2=5.0)
    assert drive.max_force_n(2.0, 9.81) == pytest.approx(50.0 + 2.0 * 14.81)


def test_a_reset_puts_a_pushed_driven_part_back_on_its_pose(make_env):
    """The arm held inside the static hand's reach pushes the parts off their poses; the next
    reset puts them back at rest, so the episode does not depend on the one before."""
    held = {"start_rad": [0.0, 0.3, 0.0], "target_rad": [0.0, 0.3, 0.0], "terminate_on_success": False}
    env = make_env(config={"task": held, "people": {"scenario": "static_hand", "drive": {"mode": "force_limited"}}})
    env.reset(seed=0)
    for _ in range(20):
        env.step(np.zeros(6, np.float32))
    actual, planned = _actual_and_planned(env)
    assert np.abs(actual - planned).max() > 0.02  # pushed off
    env.reset(seed=0)
    actual, planned = _actual_and_planned(env)
    np.testing.assert_allclose(actual, planned, atol=1e-9)
    velocity = [env.unwrapped.sim.client.getBaseVelocity(b)[0] for b in env.unwrapped.people.body_ids]
    np.testing.assert_allclose(velocity, 0.0, atol=1e-12)
