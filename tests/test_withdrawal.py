"""People withdraw from a contact (a reflex), never start against the arm, and a person at
rest does not withdraw."""

import numpy as np
import pytest

from softarm_env.world.people import MotionClock

# the arm held still where the fast hand of `hand_approach_fast` runs into it
HELD = {"task": {"start_rad": [0.0, 0.3, 0.0], "target_rad": [0.0, 0.3, 0.0], "terminate_on_success": False}}


def test_the_motion_clock_runs_back_pauses_and_runs_on():
    clock = MotionClock()
    t = np.array([0.1, 0.37, 1.0])
    np.testing.assert_array_equal(clock.times(t), t)  # exactly the env's time until a change
    clock.schedule = [(1.0, -1.0), (1.5, 0.0), (2.5, 1.0)]
    clock.advance_to(1.0)
    np.testing.assert_allclose(clock.times(np.array([1.2])), [0.8])
    clock.advance_to(1.5)
    np.testing.assert_allclose(clock.times(np.array([1.5, 2.4])), [0.5, 0.5])
    clock.advance_to(2.5)
    np.testing.assert_allclose(clock.times(np.array([3.0])), [1.0])
    assert clock.schedule == []


def _run(make_env, withdrawal: bool, steps: int = 250):
    env = make_env(config={**HELD, "people": {"scenario": "hand_approach_fast", "withdrawal": {"enabled": withdrawal}}})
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


@pytest.mark.slow
def test_a_hand_that_hits_the_arm_pulls_back_and_the_impulse_stays_bounded(make_env):
    impulse_on, contact_on, hand_on, n_on = _run(make_env, True)
    impulse_off, contact_off, hand_off, n_off = _run(make_env, False)
    assert contact_on is not None and contact_on == contact_off  # same approach until the contact
    assert n_on >= 1 and n_off == 0
    # blocked: the hand stands still for the 0.15 s reaction time (15 steps), then moves back the way it came
    np.testing.assert_allclose(hand_on[contact_on + 14], hand_on[contact_on + 1], atol=1e-9)
    towards = hand_on[contact_on] - hand_on[0]
    after = hand_on[contact_on + 30] - hand_on[contact_on + 15]
    assert np.dot(after, towards) < 0.0, (towards, after)
    assert impulse_on < 0.5 * impulse_off, (impulse_on, impulse_off)


def test_a_resting_hand_does_not_withdraw(make_env):
    env = make_env(
        config={
            "people": {"scenario": "hand_clamp"},
            "task": {"start_rad": [0.0, 0.6, 0.0], "target_rad": [0.0, -0.2, 0.0], "terminate_on_success": False},
        }
    )
    env.reset(seed=0)
    touched = False
    for _ in range(250):
        _, _, _, _, info = env.step(np.zeros(6, np.float32))
        touched |= info["peak_contact_force_n"] > 20.0
    assert touched and env.unwrapped.people.withdrawals == 0


def test_drawn_people_never_start_against_the_arm(make_env):
    env = make_env(
        config={"people": {"scenario": "random", "random": {"start_clearance_m": 0.1}}, "task": {"time_limit_s": 0.1}}
    )
    base = env.unwrapped
    for seed in range(40):
        env.reset(seed=seed)
        assert base.people.clearance_m(base.robot.body.body_id, 0.2) >= 0.1, seed


def test_only_a_person_moving_forward_withdraws():
    from softarm_env.world.motions import MotionConfig, MotionScript

    rng = np.random.default_rng(0)
    approach = MotionScript(
        MotionConfig(kind="approach", end_m=(0.5, 0.0, 0.5), speed_m_per_s=1.0, start_delay_s=0.2),
        np.array([0.0, 0.0, 0.5]),
        rng,
    )
    assert not approach.advancing(0.1)  # waiting to start
    assert approach.advancing(0.5)  # on the way (0.5 m at 1 m/s: until 0.7 s)
    assert not approach.advancing(0.8)  # arrived: at rest
    reach = MotionScript(
        MotionConfig(kind="reach_and_retreat", end_m=(0.5, 0.0, 0.5), speed_m_per_s=1.0, hold_s=1.0),
        np.array([0.0, 0.0, 0.5]),
        rng,
    )
    assert reach.advancing(0.3) and not reach.advancing(1.0) and not reach.advancing(1.8)  # reach, hold, back
    walk = MotionScript(
        MotionConfig(kind="pass_through", end_m=(1.0, 0.0, 0.5), speed_m_per_s=1.0), np.array([0.0, 0.0, 0.5]), rng
    )
    assert walk.advancing(5.0)  # walks on past the end of the path


def test_an_arrived_hand_does_not_withdraw_and_an_arriving_one_does(make_env):
    env = make_env(config={**HELD, "people": {"scenario": "hand_approach_fast"}, "perception": {"enabled": False}})
    env.reset(seed=0)
    people = env.unwrapped.people
    hand = people.parts[0].body_id
    end_s = people.scripts[0].cfg.start_delay_s + people.scripts[0].knots_s[-1]
    people.feel(end_s + 1.0, {hand: 100.0})  # pressed after it has arrived: at rest
    assert people.withdrawals == 0 and people.clocks[0].rate == 1.0
    people.feel(0.5 * end_s + 0.1, {hand: 100.0})  # pressed on its way in
    assert people.withdrawals == 1 and people.clocks[0].rate == 0.0  # blocked at once


def test_the_impulse_by_phase_sums_to_the_episode_and_finds_the_blocked_hand(make_env):
    """bench/blocked_impulse.py: each control step's impulse goes to one phase of the people's
    clocks; a hand that hits the held arm is blocked for the reaction time, pressing."""
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "bench" / "blocked_impulse.py"
    spec = importlib.util.spec_from_file_location("blocked_impulse", path)
    bench = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(bench)
    env = make_env(config={**HELD, "people": {"scenario": "hand_approach_fast"}})
    recorder = bench.PhaseRecorder()
    env.reset(seed=0)
    recorder.install(env)
    recorder.install(env)  # once only
    recorder.reset()
    impulse, blocked_steps = 0.0, 0
    for _ in range(120):
        _, _, _, _, info = env.step(np.zeros(6, np.float32))
        impulse += info["impulse_ns"]
        blocked_steps += bench.phase_of(env.unwrapped.people.clocks) == "blocked"
    totals = recorder.totals
    assert sum(t[0] for t in totals.values()) == pytest.approx(impulse, rel=1e-12)
    assert env.unwrapped.people.withdrawals >= 1 and blocked_steps > 0
    assert totals["blocked"][0] > 0.0 and totals["blocked"][2] > 0  # pressed while blocked
