"""The residual's torque fade near the target and the progress-memory observation slots."""

import numpy as np
import pytest

from softarm_env.action import ActionCodec
from softarm_env.progress import ProgressMemory


def _codec(fade_rad: float) -> ActionCodec:
    return ActionCodec(np.ones(3), np.ones(3), 0.1, "residual", 0.5, fade_start_rad=0.05, fade_length_rad=fade_rad)


def test_torque_fade_is_zero_inside_the_tolerance_and_full_beyond_it():
    codec = _codec(0.3)
    assert codec.torque_gain(0.0) == 0.0
    assert codec.torque_gain(0.05) == 0.0
    assert codec.torque_gain(0.2) == pytest.approx(0.5)
    assert codec.torque_gain(0.35) == 1.0
    assert codec.torque_gain(np.inf) == 1.0


def test_fade_acts_on_the_torque_part_only_and_zero_action_is_the_base():
    codec, base = _codec(0.3), np.array([0.1, -0.2, 0.3, 0.0, 0.5, -0.5])
    action = np.ones(6)
    near = codec.mix(base, action, distance_to_target_rad=0.01)
    np.testing.assert_array_equal(near[:3], base[:3])  # torque residual faded out
    np.testing.assert_allclose(near[3:], np.clip(base[3:] + 0.5, -1, 1))  # stiffness residual kept
    far = codec.mix(base, action, distance_to_target_rad=1.0)
    np.testing.assert_allclose(far, np.clip(base + 0.5, -1, 1))
    np.testing.assert_array_equal(codec.mix(base, np.zeros(6), 0.2), base)
    np.testing.assert_array_equal(action, np.ones(6))  # the caller's action is not changed


def test_no_fade_by_default():
    codec = ActionCodec(np.ones(3), np.ones(3), 0.1, "residual", 0.5)
    assert codec.torque_gain(0.0) == 1.0


def test_progress_memory_counts_time_without_progress():
    memory = ProgressMemory(dt_s=0.1, window_s=1.0, step_rad=0.02)
    memory.reset(1.0)
    for _ in range(5):
        memory.update(0.9)  # one improvement of 0.1 rad, then none
    assert memory.time_since_progress_s == pytest.approx(0.4)
    assert memory.progress_rad == pytest.approx(0.1)
    for _ in range(10):
        memory.update(0.9)
    assert memory.progress_rad == pytest.approx(0.0)  # the window no longer holds the fall
    assert memory.time_since_progress_s == pytest.approx(1.4)
    memory.update(0.85)
    assert memory.time_since_progress_s == 0.0
    with pytest.raises(ValueError, match="dt_s"):
        ProgressMemory(dt_s=0.0)


def test_env_observation_gains_the_progress_slots():
    import gymnasium as gym

    import softarm_env  # noqa: F401

    env = gym.make(
        "SoftArmHRC-v0",
        overrides={
            "observation": {"progress_memory": True},
            "perception": {"enabled": False},
            "people": {"scenario": "empty"},
        },
    )
    obs, _ = env.reset(seed=0)
    slices = env.unwrapped.obs_slices
    assert obs.shape == (26,) and env.observation_space.shape == (26,)
    assert obs[slices["distance_to_target_rad"]][0] == pytest.approx(
        env.unwrapped.task.distance_rad(env.unwrapped.robot.q), abs=1e-5
    )
    for _ in range(20):
        obs, *_ = env.step(np.zeros(6))
    assert obs[slices["progress_1s_rad"]][0] > 0.0  # the baseline moves towards the target
    env.close()
