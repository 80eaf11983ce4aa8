"""The momentum observer estimates the external joint torque from the joint states and the
VSA torques alone, and the reflex and the latch read it when asked."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import softarm_env  # noqa: F401
from softarm_env.config import ConfigError, load_config


def make(scenario, start, target, **controller):
    cfg = {
        "people": {"scenario": scenario, "withdrawal": {"enabled": False}},
        "task": {"start_rad": start, "target_rad": target, "time_limit_s": 3.0, "terminate_on_success": False},
        "controller": {"external_torque": "observer", "cforce_in_torque": False, **controller},
        "perception": {"enabled": False},
    }
    return gym.make("SoftArmHRC-v0", config=cfg)


def test_the_observer_matches_the_contact_torque_and_detects_at_once():
    env = make("hand_clamp", [0.0, 0.6, 0.0], [0.0, -0.2, 0.0])
    env.reset(seed=0)
    u = env.unwrapped
    first_contact = detected = None
    for step in range(300):
        _, _, _, _, info = env.step(np.zeros(6))
        r = u.contact_sensing.observer.residual_nm
        if info["peak_contact_force_n"] > 0 and first_contact is None:
            first_contact = step
        if np.any(np.abs(r) > u.config.controller.observer_threshold_nm) and detected is None:
            detected = step
    ideal = u.robot.body.external_torque_nm()  # the arm has pressed on the hand for seconds
    assert np.abs(ideal).max() > 1.0
    np.testing.assert_allclose(r, ideal, rtol=0.05, atol=0.02)
    assert first_contact is not None and detected is not None and 0 <= detected - first_contact <= 2


def test_free_motion_raises_no_alarm():
    env = make("empty", [0.0, 0.0, 0.0], [0.6, 0.8, 0.6])
    env.reset(seed=0)
    u = env.unwrapped
    worst = 0.0
    for _ in range(300):
        env.step(np.zeros(6))
        worst = max(worst, np.abs(u.contact_sensing.observer.residual_nm).max())
        assert not u.commander.latch.latched
    assert worst < 0.1 * u.config.controller.observer_threshold_nm


def test_the_reflex_reads_the_observer():
    env = make("hand_clamp", [0.0, 0.6, 0.0], [0.0, -0.2, 0.0], residual_reflex_gain=0.3)
    env.reset(seed=0)
    u = env.unwrapped
    for _ in range(150):
        env.step(np.zeros(7))
    held = u.commander.reflex.torque_nm
    assert np.abs(held).max() > 0.3
    np.testing.assert_array_equal(held, u.contact_sensing.observer.residual_nm)


def test_an_unknown_source_is_refused_by_name():
    with pytest.raises(ConfigError, match="external_torque"):
        load_config(None, {"controller": {"external_torque": "psychic"}})


def test_a_gain_too_high_for_the_control_step_is_refused():
    with pytest.raises(ConfigError, match="observer_gain_per_s = 150.0 times sim.control_dt_s"):
        load_config(None, {"controller": {"external_torque": "observer", "observer_gain_per_s": 150.0}})


@pytest.mark.parametrize("source", ["observer", "contacts"])
def test_the_felt_torque_slot_reads_what_the_arm_feels(source):
    env = make("hand_clamp", [0.0, 0.6, 0.0], [0.0, -0.2, 0.0], external_torque=source)
    env = gym.make("SoftArmHRC-v0", config=env.unwrapped.config, overrides={"observation": {"felt_torque": True}})
    obs, _ = env.reset(seed=0)
    u = env.unwrapped
    limit = u.config.observation.felt_torque_max_nm
    assert u.obs_slices["felt_torque_nm"] == slice(obs.shape[0] - 3, obs.shape[0])
    np.testing.assert_array_equal(obs[-3:], 0.0)
    pressed = 0
    for _ in range(150):
        obs, _, _, _, info = env.step(np.zeros(6))
        felt = u.contact_sensing.torque_nm
        if source == "contacts":
            expected = u.robot.body.external_torque_nm() if info["peak_contact_force_n"] > 0 else np.zeros(3)
            np.testing.assert_allclose(felt, expected, atol=1e-9)
        np.testing.assert_allclose(obs[-3:], np.clip(felt, -limit, limit), atol=1e-5)
        pressed += np.abs(felt).max() > 1.0
    assert pressed > 10  # the arm pressed on the hand for many steps
