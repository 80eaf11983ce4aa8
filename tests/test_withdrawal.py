"""People withdraw from a contact (a reflex), never start against the arm, and a person at
rest does not withdraw."""

import numpy as np

from softarm_env.world.people import MotionClock

# the arm held still where the fast hand of `hand_approach_fast` runs into it
HELD = {"task": {"start_rad": [0.0, 0.3, 0.0], "target_rad": [0.0, 0.3, 0.0], "terminate_on_success": False}}


def test_the_motion_clock_runs_back_pauses_and_runs_on():
    clock = MotionClock()
    t = np.array([0.1, 0.37, 1.0])
    np.testing.assert_array_equal(clock.times(t), t)   # exactly the env's time until a change
    clock.schedule = [(1.0, -1.0), (1.5, 0.0), (2.5, 1.0)]
    clock.advance_to(1.0)
    np.testing.assert_allclose(clock.times(np.array([1.2])), [0.8])
    clock.advance_to(1.5)
    np.testing.assert_allclose(clock.times(np.array([1.5, 2.4])), [0.5, 0.5])
    clock.advance_to(2.5)
    np.testing.assert_allclose(clock.times(np.array([3.0])), [1.0])
    assert clock.schedule == []


def _run(make_env, withdrawal: bool, steps: int = 250):
    env = make_env(config={**HELD, "people": {"scenario": "hand_approach_fast",
                                               "withdrawal": {"enabled": withdrawal}}})
    env.reset(seed=0)
    base = env.unwrapped
    hand = base.people.parts[0].body_id
    impulse, first_contact, hand_x = 0.0, None, []
    for k in range(steps):
        _, _, _, _, info = env.step(np.zeros(6, np.float32))
        impulse += info["impulse_ns"]
        if first_contact is None and info["peak_contact_force_n"] >= 20.0:
            first_contact = k
        hand_x.append(base.sim.client.getBasePositionAndOrientation(hand)[0])
    return impulse, first_contact, np.array(hand_x), base.people.withdrawals


def test_a_hand_that_hits_the_arm_pulls_back_and_the_impulse_stays_bounded(make_env):
    impulse_on, contact_on, hand_on, n_on = _run(make_env, True)
    impulse_off, contact_off, hand_off, n_off = _run(make_env, False)
    assert contact_on is not None and contact_on == contact_off   # same approach until the contact
    assert n_on >= 1 and n_off == 0
    # blocked: the hand stands still for the 0.15 s reaction time (15 steps), then moves back the way it came
    np.testing.assert_allclose(hand_on[contact_on + 14], hand_on[contact_on + 1], atol=1e-9)
    towards = hand_on[contact_on] - hand_on[0]
    after = hand_on[contact_on + 30] - hand_on[contact_on + 15]
    assert np.dot(after, towards) < 0.0, (towards, after)
    assert impulse_on < 0.5 * impulse_off, (impulse_on, impulse_off)


def test_a_resting_hand_does_not_withdraw(make_env):
    env = make_env(config={"people": {"scenario": "hand_clamp"},
                           "task": {"start_rad": [0.0, 0.6, 0.0], "target_rad": [0.0, -0.2, 0.0],
                                    "terminate_on_success": False}})
    env.reset(seed=0)
    touched = False
    for _ in range(250):
        _, _, _, _, info = env.step(np.zeros(6, np.float32))
        touched |= info["peak_contact_force_n"] > 20.0
    assert touched and env.unwrapped.people.withdrawals == 0


def test_drawn_people_never_start_against_the_arm(make_env):
    env = make_env(config={"people": {"scenario": "random", "random": {"start_clearance_m": 0.1}},
                           "task": {"time_limit_s": 0.1}})
    base = env.unwrapped
    for seed in range(40):
        env.reset(seed=seed)
        assert base.people.clearance_m(base.robot.body.body_id, 0.2) >= 0.1, seed
