"""The decision rate (controller.decision_steps), the action interfaces
(controller.action_interface), the StepCommander and the registered variants."""

from __future__ import annotations

import pickle

import gymnasium as gym
import numpy as np
import pytest

import softarm_env  # noqa: F401
from agents.evaluation.episodes import run_episode
from agents.policies.baselines import BaselinePolicy
from softarm_env.config import ConfigError, load_config
from softarm_env.step_info import merge_step_infos
from softarm_env.variants import VARIANTS, preset

# the arm sweeps in yaw into a hand held across its path, the C-force out of the torque: contact
CRASH = {
    "people": {"scenario": "hand_block", "withdrawal": {"enabled": False}},
    "task": {"start_rad": [-0.8, 0.5, 0.3], "target_rad": [0.8, 0.5, 0.3], "time_limit_s": 1.5},
    "controller": {"cforce_in_torque": False},
    "observation": {"info_level": "minimal"},
    "perception": {"enabled": False},
}


def make(overrides: dict, base: dict = CRASH) -> gym.Env:
    return gym.make("SoftArmHRC-v0", config=base, overrides=overrides)


def test_a_decision_is_its_control_steps_with_the_action_held():
    k = 5
    one, many = make({}), make({"controller": {"decision_steps": k}})
    action = np.array([0.2, -0.1, 0.05, 0.1, -0.3, 0.0], np.float32)
    one.reset(seed=0)
    many.reset(seed=0)
    assert many.unwrapped.dt == pytest.approx(k * one.unwrapped.dt)
    peak_seen = False
    for _ in range(20):
        rewards, impulse, peak, terms = 0.0, 0.0, 0.0, 0.0
        for _ in range(k):
            obs1, r, term1, trunc1, info1 = one.step(action)
            rewards += r
            impulse += info1["impulse_ns"]
            peak = max(peak, info1["peak_contact_force_n"])
            terms += info1["reward_impact"]
            if term1 or trunc1:
                break
        obs5, r5, term5, trunc5, info5 = many.step(action)
        np.testing.assert_array_equal(obs1, obs5)
        assert r5 == pytest.approx(rewards, rel=1e-12, abs=1e-12)
        assert info5["impulse_ns"] == pytest.approx(impulse, rel=1e-12, abs=1e-15)
        assert info5["reward_impact"] == pytest.approx(terms, rel=1e-12, abs=1e-15)
        assert info5["peak_contact_force_n"] == peak
        peak_seen |= peak > 0
        assert (term5, trunc5) == (term1, trunc1)
        assert many.unwrapped.elapsed_steps == one.unwrapped.elapsed_steps
        if term1 or trunc1:
            break
    assert peak_seen, "the crash episode should touch the hand"


def test_a_decision_stops_at_the_control_step_where_the_episode_ends():
    env = gym.make(
        "SoftArmHRC-v0",
        overrides={
            "perception": {"enabled": False},
            "controller": {"decision_steps": 7},
            "task": {"time_limit_s": 0.5},
        },
    )
    env.reset(seed=1)
    steps = 0
    while True:
        _, _, term, trunc, info = env.step(np.zeros(6))
        steps += 1
        if term or trunc:
            break
    # 50 control steps: 7 full decisions of 7, then one of 1 (too short a time to succeed)
    assert trunc and info["truncation_reason"] == "time_limit"
    assert env.unwrapped.elapsed_steps == 50 and steps == 8


def test_merged_info_sums_impulse_and_terms_and_takes_the_largest_peaks():
    a = {
        "impulse_ns": 0.1,
        "cost": 1.0,
        "reward_progress": 0.5,
        "reward_success": 0.0,
        "reward_impact": -1.0,
        "reward_time": -0.01,
        "peak_contact_force_n": 20.0,
        "peak_force_by_part_n": {"hand": 20.0},
        "force_limit_ratio_by_part": {"hand": 0.2},
        "is_success": False,
        "d_min_m": 0.3,
    }
    b = {
        **a,
        "impulse_ns": 0.2,
        "cost": 0.0,
        "peak_contact_force_n": 10.0,
        "peak_force_by_part_n": {"forearm": 5.0, "hand": 10.0},
        "force_limit_ratio_by_part": {"forearm": 0.1, "hand": 0.1},
        "is_success": True,
        "d_min_m": 0.2,
    }
    m = merge_step_infos(a, b)
    assert m["impulse_ns"] == pytest.approx(0.3) and m["cost"] == 1.0 and m["reward_impact"] == -2.0
    assert m["peak_contact_force_n"] == 20.0
    assert m["peak_force_by_part_n"] == {"hand": 20.0, "forearm": 5.0}
    assert m["force_limit_ratio_by_part"] == {"hand": 0.2, "forearm": 0.1}
    assert m["is_success"] is True and m["d_min_m"] == 0.2  # the later step's


def test_the_shared_gain_is_the_per_joint_gain_on_every_joint():
    shared = make({"controller": {"action_interface": "shared_gain"}})
    per_joint = make({"controller": {"residual_torque": "cforce_gain"}})
    assert shared.action_space.shape == (1,)
    shared.reset(seed=0)
    per_joint.reset(seed=0)
    rng = np.random.default_rng(0)
    for _ in range(60):
        a = rng.uniform(-1, 1)
        o1, r1, *_ = shared.step(np.array([a], np.float32))
        o2, r2, *_ = per_joint.step(np.array([a, a, a, 0, 0, 0], np.float32))
        np.testing.assert_array_equal(o1, o2)
        assert r1 == r2


def test_the_softening_entry_scales_the_stiffness_laws_softening_and_zero_is_the_shared_gain():
    # V-VST softens the arm while it moves fast (no perception here, so CF-VST would not)
    vst = {"policy": "v_vst", "max_fraction": 1.0, "min_fraction": 0.68}
    softening = make({"controller": {"action_interface": "shared_gain_softening", "stiffness": vst}})
    gain_only = make({"controller": {"action_interface": "shared_gain", "stiffness": vst}})
    softer = make({"controller": {"action_interface": "shared_gain_softening", "stiffness": vst}})
    assert softening.action_space.shape == (2,)
    for env in (softening, gain_only, softer):
        env.reset(seed=0)
    rng = np.random.default_rng(1)
    differs = False
    for _ in range(60):
        a = rng.uniform(-1, 1)
        o1, r1, *_ = softening.step(np.array([a, 0.0], np.float32))
        o2, r2, *_ = gain_only.step(np.array([a], np.float32))
        np.testing.assert_array_equal(o1, o2)  # b = 0: exactly the shared gain
        assert r1 == r2
        o3, *_ = softer.step(np.array([a, 1.0], np.float32))
        differs |= not np.array_equal(o1, o3)
    assert differs  # the sweep softens the law, so b acts
    with pytest.raises(ConfigError, match="shared_gain_softening"):
        load_config(None, {"controller": {"action_interface": "shared_gain_softening", "action_mode": "absolute"}})


def test_the_softening_entry_comes_before_the_reflex_and_reads_the_laws_maximum_from_the_config():
    vst = {"policy": "v_vst", "max_fraction": 0.8, "min_fraction": 0.5}
    reflex = {"residual_reflex_gain": 1.0, "stiffness": vst}
    softening = make({"controller": {"action_interface": "shared_gain_softening", **reflex}})
    gain_only = make({"controller": {"action_interface": "shared_gain", **reflex}})
    codec = softening.unwrapped.codec
    s_min = softening.unwrapped.config.arm.min_stiffness_fraction
    assert codec.law_max_command == pytest.approx(2 * (0.8 - s_min) / (1 - s_min) - 1)
    assert softening.action_space.shape == (3,)
    softening.reset(seed=0)
    gain_only.reset(seed=0)
    for i in range(60):
        a, r = 0.5, (1.0 if i % 3 else -1.0)
        o1, r1, *_ = softening.step(np.array([a, 0.0, r], np.float32))
        o2, r2, *_ = gain_only.step(np.array([a, r], np.float32))
        np.testing.assert_array_equal(o1, o2)
        assert r1 == r2


def test_the_softening_acts_only_below_the_laws_maximum_and_stops_at_the_arms_minimum():
    from softarm_env.action import SOFTENING_BASE, ActionCodec

    codec = ActionCodec(
        np.ones(3), np.ones(3), 0.1, "residual", 0.3, interface="shared_gain_softening", law_max_stiffness_fraction=1.0
    )
    u_base = np.array([1.0, 0.2, -0.5])  # at the law's maximum, softened a little, softened more
    base = np.concatenate([np.zeros(3), u_base])
    cforce, torque = np.zeros(3), np.zeros(3)
    for b in (-1.0, -0.3, 0.0, 0.5, 1.0):
        u = codec.mix(base, np.array([0.0, b]), cforce_nm=cforce, base_torque_nm=torque)[3:]
        expected = np.clip(u_base - (SOFTENING_BASE**b - 1.0) * (1.0 - u_base), -1.0, 1.0)
        np.testing.assert_allclose(u, expected)
        if b == 0.0:
            np.testing.assert_array_equal(u, u_base)  # bit for bit the base
        assert u[0] == 1.0  # where the law does not soften, the entry does nothing
    u_softest = codec.mix(base, np.array([0.0, 1.0]), cforce_nm=cforce, base_torque_nm=torque)[3:]
    assert u_softest[2] == -1.0 and u_softest[1] < 0.2  # the arm's minimum, then clipped
    # a law whose maximum is below the arm's: softening is measured from the law's own maximum
    capped = ActionCodec(
        np.ones(3), np.ones(3), 0.1, "residual", 0.3, interface="shared_gain_softening", law_max_stiffness_fraction=0.55
    )
    u_cap = np.full(3, capped.law_max_command)
    out = capped.mix(np.concatenate([np.zeros(3), u_cap]), np.array([0.0, 1.0]), cforce_nm=cforce, base_torque_nm=torque)
    np.testing.assert_allclose(out[3:], u_cap)
    assert capped.law_max_command == pytest.approx(0.0)


@pytest.mark.parametrize("interface", ["joint_position", "joint_delta"])
def test_a_joint_interface_at_zero_residual_is_the_baseline(interface):
    joint = make({"controller": {"action_interface": interface}})
    base = make({})
    assert joint.action_space.shape == (3,)
    joint.reset(seed=0)
    base.reset(seed=0)
    for _ in range(80):
        o1, r1, t1, *_ = joint.step(np.zeros(3, np.float32))
        o2, r2, t2, *_ = base.step(np.zeros(6, np.float32))
        np.testing.assert_array_equal(o1[: len(o2)], o2)
        if interface == "joint_delta":  # and its tracked target, last, is the task's target
            np.testing.assert_allclose(o1[len(o2) :], joint.unwrapped.task.target_rad, rtol=1e-6)
        if t1 or t2:
            break


def test_absolute_joint_positions_span_the_joint_range_and_the_pd_tracks_them():
    env = gym.make("SoftArmHRCReach-v0", overrides={"controller": {"action_interface": "joint_position"}})
    env.reset(seed=0)
    u = env.unwrapped
    lower, upper = u.robot.kinematics.lower_limit_rad, u.robot.kinematics.upper_limit_rad
    u.commander.decide(np.array([-1.0, 1.0, 0.0]))
    np.testing.assert_allclose(
        u.commander.joint_target_rad(u.task.target_rad), [lower[0], upper[1], 0.5 * (lower[2] + upper[2])]
    )
    goal = np.array([0.3, 0.4, -0.2])
    action = 2 * (goal - lower) / (upper - lower) - 1
    for _ in range(80):  # 4 s at 20 Hz
        env.step(action.astype(np.float32))
    np.testing.assert_allclose(u.robot.q, goal, atol=0.03)


def test_joint_increments_move_the_tracked_target_once_per_decision_within_the_limits():
    env = gym.make("SoftArmHRCReach-v0")  # joint_delta
    env.reset(seed=0)
    u = env.unwrapped
    start = u.robot.q.copy()
    env.step(np.array([1.0, 0.0, -0.5], np.float32))
    step = u.config.controller.joint_delta_max_rad
    np.testing.assert_allclose(u.commander.joint_target_rad(u.task.target_rad), start + [step, 0.0, -0.5 * step])
    for _ in range(200):
        env.step(np.array([1.0, 0.0, 0.0], np.float32))
    assert u.commander.joint_target_rad(u.task.target_rad)[0] == pytest.approx(u.robot.kinematics.upper_limit_rad[0])


def test_the_target_error_slot_is_target_minus_joint_angles_and_comes_last():
    only = {"target_error": True, "tracked_target_error": False, "tracked_target_error_max_rad": 0.0}
    env = gym.make("SoftArmHRCReach-v0", overrides={"observation": only})
    obs, _ = env.reset(seed=3)
    u = env.unwrapped
    for _ in range(3):
        np.testing.assert_allclose(obs[-3:], u.task.target_rad - u.robot.q, atol=1e-6)
        np.testing.assert_allclose(obs[:3], u.robot.q, atol=1e-6)
        obs, *_ = env.step(np.array([0.5, -0.5, 1.0], np.float32))
    without = gym.make("SoftArmHRCReach-v0", overrides={"observation": {**only, "target_error": False}})
    assert without.observation_space.shape[0] == env.observation_space.shape[0] - 3


def test_the_tracked_target_error_slot_is_what_the_increments_still_have_to_add():
    env = gym.make("SoftArmHRCReach-v0", overrides={"observation": {"tracked_target_error_max_rad": 0.0}})
    obs, _ = env.reset(seed=3)
    u = env.unwrapped
    assert u.obs_slices["tracked_target_error_rad"] == slice(obs.shape[0] - 3, obs.shape[0])
    tracked = u.robot.q.copy()  # the increments' sum starts at the start configuration
    step = u.config.controller.joint_delta_max_rad
    for action in ([1.0, 0.0, -1.0], [0.5, -0.5, 1.0], [0.0, 1.0, 0.0]):
        np.testing.assert_allclose(obs[-3:], u.task.target_rad - tracked, atol=1e-6)
        np.testing.assert_allclose(obs[u.obs_slices["joint_target_rad"]], tracked, atol=1e-6)
        np.testing.assert_allclose(obs[u.obs_slices["target_error_rad"]], u.task.target_rad - u.robot.q, atol=1e-6)
        obs, *_ = env.step(np.array(action, np.float32))
        tracked = tracked + step * np.array(action)
    # the baseline policy (it reads the tracked target by name) still reaches
    assert run_episode(BaselinePolicy(env), env, seed=2)["success"]
    with pytest.raises(ConfigError, match="tracked_target_error needs a joint interface"):
        load_config(None, {"observation": {"tracked_target_error": True}})
    with pytest.raises(ConfigError, match="set tracked_target_error: true"):
        load_config(None, {"observation": {"tracked_target_error_max_rad": 0.1}})
    clipped = gym.make("SoftArmHRCReach-v0")  # the preset clips it at 0.1 rad
    assert clipped.unwrapped.config.observation.tracked_target_error_max_rad == 0.1
    obs, _ = clipped.reset(seed=3)
    c = clipped.unwrapped
    error = c.task.target_rad - c.commander.joint_target_rad(c.task.target_rad)
    assert np.abs(error).max() > 0.1  # the episode starts far from its target
    np.testing.assert_allclose(obs[-3:], np.clip(error, -0.1, 0.1), atol=1e-6)


@pytest.mark.parametrize("target_error", [True, False])
def test_the_baseline_policy_reaches_in_the_reach_task_whatever_slots_follow(target_error):
    # it reads the tracked target by its slot's name, not by its place
    slots = {"target_error": target_error, "tracked_target_error": target_error}
    slots["tracked_target_error_max_rad"] = 0.1 if target_error else 0.0
    env = gym.make("SoftArmHRCReach-v0", overrides={"observation": slots})
    policy = BaselinePolicy(env)
    row = run_episode(policy, env, seed=2)
    assert row["success"], row


def test_the_baseline_policy_reads_the_tracked_target_in_the_absolute_variant():
    # there the progress and seen-person slots come before the joint target and the target error
    env = gym.make("SoftArmHRCAbsolute-v0", overrides={"perception": {"enabled": False}})
    policy = BaselinePolicy(env)
    obs, _ = env.reset(seed=1)
    u = env.unwrapped
    for _ in range(3):
        tracked = u.commander.joint_target_rad(u.task.target_rad)
        expected = np.clip((u.task.target_rad - tracked) / u.config.controller.joint_delta_max_rad, -1, 1)
        action = policy.action(obs)
        np.testing.assert_allclose(action, expected, atol=1e-5)
        obs, *_ = env.step(action)


def test_bad_interface_settings_and_actions_are_refused_by_name():
    with pytest.raises(ConfigError, match="shared_gain"):
        load_config(None, {"controller": {"action_interface": "shared_gain", "action_mode": "absolute"}})
    with pytest.raises(ConfigError, match="action_interface"):
        load_config(None, {"controller": {"action_interface": "joint_delta", "residual_torque": "cforce_gain"}})
    with pytest.raises(ConfigError, match="decision_steps"):
        load_config(None, {"controller": {"decision_steps": 0}})
    env = gym.make("SoftArmHRCGain-v0", overrides={"perception": {"enabled": False}})
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"shape \(6,\); expected \(1,\) for action_interface 'shared_gain'"):
        env.step(np.zeros(6))


@pytest.mark.parametrize("env_id", list(VARIANTS))
def test_every_variant_is_registered_as_a_preset_of_the_one_env(env_id):
    env = gym.make(env_id, overrides={"task": {"time_limit_s": 0.3}})
    cfg = env.unwrapped.config
    assert cfg.task.time_limit_s == 0.3  # the user's overrides win over the preset
    expected = load_config(None, {**preset(env_id), "task": {"time_limit_s": 0.3}})
    assert cfg == expected
    obs, _ = env.reset(seed=0)
    assert env.observation_space.contains(obs)
    obs, *_ = env.step(env.action_space.sample())
    assert env.observation_space.contains(obs)
    copy = pickle.loads(pickle.dumps(env.unwrapped))  # rebuilds the same variant
    assert copy.config == cfg


def test_an_unknown_variant_is_refused():
    with pytest.raises(ValueError, match="SoftArmHRCNope-v0"):
        preset("SoftArmHRCNope-v0")


def test_the_tracked_target_error_slot_under_joint_position_targets():
    # absolute joint_position: the PD tracks the action's target itself (no increments)
    overrides = {"controller": {"action_interface": "joint_position"}, "observation": {"tracked_target_error_max_rad": 0.0}}
    env = gym.make("SoftArmHRCReach-v0", overrides=overrides)
    obs, _ = env.reset(seed=4)
    u = env.unwrapped
    lower, upper = u.robot.kinematics.lower_limit_rad, u.robot.kinematics.upper_limit_rad
    for action in ([0.2, -0.4, 0.6], [-1.0, 1.0, 0.0]):
        obs, *_ = env.step(np.array(action, np.float32))
        target = lower + (np.array(action) + 1.0) / 2.0 * (upper - lower)
        np.testing.assert_allclose(obs[-3:], u.task.target_rad - target, atol=1e-5)
