"""The residual's torque fade near the target and the progress-memory observation slots."""

import numpy as np
import pytest

from softarm_env.action import ActionCodec
from softarm_env.config import load_config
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


def test_cforce_gain_residual_scales_the_cforce_inside_the_torque():
    codec = ActionCodec(np.full(3, 2.0), np.ones(3), 0.1, "residual", 0.5, residual_torque="cforce_gain")
    torque, cforce = np.array([0.6, -0.4, 0.2]), np.array([0.4, -0.6, 0.0])  # N m; max torque 2 N m
    base = np.concatenate([torque / 2.0, [0.0, 0.5, -0.5]])
    np.testing.assert_array_equal(codec.mix(base, np.zeros(6), cforce_nm=cforce, base_torque_nm=torque), base)
    action = np.array([1.0, 1.0, 1.0, 0.2, 0.0, 0.0])
    mixed = codec.mix(base, action, cforce_nm=cforce, base_torque_nm=torque)
    np.testing.assert_allclose(mixed[:3], (torque - cforce) / 2.0)  # a = 1: gain 0, the C-force taken out
    np.testing.assert_allclose(mixed[3:], base[3:] + 0.5 * action[3:])  # stiffness stays additive
    doubled = codec.mix(base, np.array([-1.0, -1.0, -1.0, 0, 0, 0]), cforce_nm=cforce, base_torque_nm=torque)
    np.testing.assert_allclose(doubled[:3], (torque + cforce) / 2.0)  # gain 2
    with pytest.raises(ValueError, match="cforce_nm"):
        codec.mix(base, action)
    with pytest.raises(ValueError, match="'sideways'"):
        ActionCodec(np.ones(3), np.ones(3), 0.1, "residual", 0.5, residual_torque="sideways")


def test_cforce_gain_works_on_the_unclipped_base_torque():
    # Arimoto 1 N m + C-force 2 N m saturates the base command at the 2 N m limit; gain 0 must
    # leave the Arimoto part (0.5), not the clipped command less the C-force (1 - 1 = 0)
    codec = ActionCodec(np.full(3, 2.0), np.ones(3), 0.1, "residual", 0.5, residual_torque="cforce_gain")
    cforce, torque = np.full(3, 2.0), np.full(3, 3.0)
    base = np.concatenate([np.ones(3), np.zeros(3)])  # the clipped command
    mixed = codec.mix(base, np.array([1.0, 1.0, 1.0, 0, 0, 0]), cforce_nm=cforce, base_torque_nm=torque)
    np.testing.assert_allclose(mixed[:3], 0.5)


def test_cforce_gain_needs_residual_mode():
    from softarm_env.config import ConfigError, load_config

    with pytest.raises(ConfigError, match="'absolute'"):
        load_config(None, {"controller": {"action_mode": "absolute", "residual_torque": "cforce_gain"}})


def test_escape_rule_drops_the_gain_only_when_stuck():
    import gymnasium as gym

    import softarm_env  # noqa: F401
    from agents.policies.baselines import ESCAPE_OVERRIDES, EscapePolicy, escape_overrides

    env = gym.make("SoftArmHRC-v0", overrides={**escape_overrides(0.2), "perception": {"enabled": False}})
    policy = EscapePolicy(env, after_s=0.5, gain=0.25)
    obs, _ = env.reset(seed=0)
    slots = env.unwrapped.obs_slices
    careful = EscapePolicy(env, after_s=0.5, gain=0.0, clear_m=0.2)  # a person seen that close keeps the avoidance
    obs[slots["cartesian_distance_m"]] = 0.0  # unseen space next to the arm does not stop the rule
    for rule, since_s, near_m, gain_drop in [
        (policy, 0.2, 1.0, 0.0),  # not stuck for long enough
        (policy, 0.7, 1.0, 0.75),  # stuck: gain 0.25
        (careful, 0.7, 0.1, 0.0),  # stuck, but a person within 0.2 m
        (careful, 0.7, 0.3, 1.0),  # stuck, nobody that close: gain 0
    ]:
        obs[slots["time_since_progress_s"]], obs[slots["seen_person_distance_m"]] = since_s, near_m
        np.testing.assert_allclose(rule.action(obs), [gain_drop] * 3 + [0, 0, 0])
    settle = EscapePolicy(env, after_s=0.5, gain=0.0, clear_m=0.2, near_rad=0.3)  # also lets go near the target
    for to_target_rad, since_s, near_m, gain_drop in [
        (0.2, 0.1, 0.3, 1.0),  # near the target, making progress, nobody seen close: gain 0
        (0.2, 0.1, 0.1, 0.0),  # near the target, but a person within 0.2 m
        (0.5, 0.1, 0.3, 0.0),  # far from the target and not stuck: the baseline
        (0.5, 0.7, 0.3, 1.0),  # far and stuck: the escape as before
    ]:
        obs[slots["distance_to_target_rad"]], obs[slots["time_since_progress_s"]] = to_target_rad, since_s
        obs[slots["seen_person_distance_m"]] = near_m
        np.testing.assert_allclose(settle.action(obs), [gain_drop] * 3 + [0, 0, 0])
    wary = EscapePolicy(env, after_s=0.5, gain=0.0, clear_m=0.05, near_rad=0.3, near_clear_m=0.2)
    for to_target_rad, since_s, near_m, gain_drop in [
        (0.2, 0.1, 0.1, 0.0),  # near the target, a person seen within the near clearance
        (0.2, 0.1, 0.25, 1.0),  # near the target, nobody within 0.2 m
        (0.5, 0.7, 0.1, 1.0),  # far and stuck: the escape's own clearance of 5 cm
    ]:
        obs[slots["distance_to_target_rad"]], obs[slots["time_since_progress_s"]] = to_target_rad, since_s
        obs[slots["seen_person_distance_m"]] = near_m
        np.testing.assert_allclose(wary.action(obs), [gain_drop] * 3 + [0, 0, 0])
    with pytest.raises(ValueError, match="-0.3"):
        EscapePolicy(env, near_rad=-0.3)
    with pytest.raises(ValueError, match="nan"):
        EscapePolicy(env, near_rad=0.3, near_clear_m=float("nan"))
    with pytest.raises(ValueError, match="nan"):
        EscapePolicy(env, after_s=float("nan"))
    with pytest.raises(ValueError, match="-0.1"):
        EscapePolicy(env, clear_m=-0.1)
    env.close()
    other = gym.make(
        "SoftArmHRC-v0", overrides={"controller": {"residual_torque": "cforce_gain"}, "perception": {"enabled": False}}
    )
    with pytest.raises(ValueError, match="progress_memory"):
        EscapePolicy(other)
    other.close()
    without_slot = gym.make("SoftArmHRC-v0", overrides={**ESCAPE_OVERRIDES, "perception": {"enabled": False}})
    with pytest.raises(ValueError, match="seen_person_distance"):
        EscapePolicy(without_slot, clear_m=0.2)
    without_slot.close()
    near = {**escape_overrides(0.2), "perception": {"enabled": False}}
    near["observation"] = {**near["observation"], "seen_person_distance_max_m": 0.3}
    clipped = gym.make("SoftArmHRC-v0", overrides=near)
    obs, _ = clipped.reset(seed=0)  # nobody seen: the slot reads the clip, not the camera range
    assert obs[-1] == pytest.approx(0.3) and clipped.observation_space.high[-1] == pytest.approx(0.3)
    near["observation"]["seen_person_distance_max_m"] = 0.2
    with pytest.raises(ValueError, match="seen_person_distance_max_m above it"):
        EscapePolicy(load_config(None, near), clear_m=0.2)
    with pytest.raises(ValueError, match="near_clear_m 0.25 needs observation.seen_person_distance_max_m above it"):
        EscapePolicy(load_config(None, near), clear_m=0.05, near_rad=1.0, near_clear_m=0.25)
    clipped.close()


def test_contact_latch_needs_an_unbroken_contact():
    from softarm_env.progress import ContactLatch

    latch = ContactLatch(latch_s=0.03, dt_s=0.01)  # three steps
    for touched in (True, True, False, True, True):
        latch.update(touched)
    assert not latch.latched  # the break restarted the count
    latch.update(True)
    assert latch.latched
    latch.update(False)
    assert latch.latched  # for the rest of the episode
    latch.reset()
    assert not latch.latched
    never = ContactLatch(latch_s=0.0, dt_s=0.01)
    for _ in range(100):
        never.update(True)
    assert not never.latched
    assert ContactLatch(latch_s=0.3, dt_s=0.01).latch_steps == 30  # 0.3 / 0.01 rounds below 30
    assert ContactLatch(latch_s=0.025, dt_s=0.01).latch_steps == 3  # at least latch_s
    for bad in ({"latch_s": -1.0, "dt_s": 0.01}, {"latch_s": np.inf, "dt_s": 0.01}, {"latch_s": 0.1, "dt_s": 0.0}):
        with pytest.raises(ValueError, match="latch_s"):
            ContactLatch(**bad)


def test_contact_reflex_holds_the_felt_torque_for_its_hold_then_lets_go():
    from softarm_env.control.reflex import ContactReflex

    reflex = ContactReflex(hold_s=0.03, dt_s=0.01)  # three steps
    assert not reflex.torque_nm.any()
    reflex.update(True, np.array([1.0, -2.0, 0.5]))
    held = []
    for _ in range(5):
        held.append(reflex.torque_nm.copy())
        reflex.update(False)
    assert [h.tolist() for h in held[:3]] == [[1.0, -2.0, 0.5]] * 3 and not np.any(held[3:])
    reflex.update(True, np.array([0.0, 1.0, 0.0]))
    reflex.reset()
    assert not reflex.torque_nm.any()
    with pytest.raises(ValueError, match="hold_s"):
        ContactReflex(hold_s=float("nan"), dt_s=0.01)


def test_reflex_entry_only_where_the_codec_is_residual_or_tracks_a_joint_target():
    from softarm_env.action import ActionCodec

    args = (np.full(3, 10.0), np.full(3, 5.0), 0.1)
    residual = ActionCodec(*args, "residual", 0.3, reflex_gain=0.5)
    assert residual.space.shape == (7,) and ActionCodec(*args, "absolute", 0.3, reflex_gain=0.5).space.shape == (6,)
    for interface in ("joint_delta", "joint_position"):  # absolute: the PD's torque gains the reflex's
        assert ActionCodec(*args, "absolute", 0.3, reflex_gain=0.5, interface=interface).space.shape == (4,)
    with pytest.raises(ValueError, match="residual_reflex_gain 0.5 adds an action entry.*'absolute' with 'command'"):
        load_config(None, {"controller": {"action_mode": "absolute", "residual_reflex_gain": 0.5}})
    base = np.array([0.1, 0.2, -0.3, 0.0, 0.5, 1.0])
    felt = np.array([2.0, -4.0, 1.0])
    a = residual.check(np.array([0.2, 0, 0, 0, 0, 0, -1.0]))  # r <= 0: no reflex
    np.testing.assert_allclose(residual.mix(base, a, reflex_nm=felt), np.clip(base + 0.3 * a[:6], -1, 1))
    a[6] = 0.5
    expected = base + 0.3 * a[:6]
    expected[:3] += 0.5 * 0.5 * felt / 10.0
    np.testing.assert_allclose(residual.mix(base, a, reflex_nm=felt), np.clip(expected, -1, 1))
    with pytest.raises(ValueError, match="shape"):
        residual.check(np.zeros(6))
    with pytest.raises(ValueError, match="reflex_gain"):
        ActionCodec(*args, "residual", 0.3, reflex_gain=-1.0)


def test_reflex_entry_in_the_gain_residual_and_in_the_rules():
    """With cforce_gain the reflex adds to the gain-scaled torque; the escape rule sets r = 1,
    escape:inf never escapes, and a config cannot ask for a reflex with no hold."""
    from agents.policies.baselines import EscapePolicy
    from agents.policies.loading import load_policy

    codec = ActionCodec(
        np.full(3, 10.0), np.full(3, 5.0), 0.1, "residual", 0.3, residual_torque="cforce_gain", reflex_gain=0.3
    )
    base, cforce, torque = np.zeros(6), np.array([2.0, -1.0, 0.5]), np.array([1.0, 2.0, -1.0])
    felt = np.array([0.0, -3.0, 1.0])
    a = codec.check(np.array([1.0, 0.5, 0.0, 0, 0, 0, 1.0]))
    expected = (torque - a[:3] * cforce + 0.3 * felt) / 10.0
    np.testing.assert_allclose(codec.mix(base, a, np.inf, cforce, torque, felt)[:3], expected)
    overrides = {"observation": {"progress_memory": True, "seen_person_distance": True}, "perception": {"enabled": False}}
    overrides["controller"] = {"residual_torque": "cforce_gain", "residual_reflex_gain": 0.3}
    cfg = load_config(None, overrides)
    obs = np.zeros(27, dtype=np.float32)
    np.testing.assert_array_equal(EscapePolicy(cfg, 0.5, 0.0, 0.05).action(obs), [0, 0, 0, 0, 0, 0, 1])
    never, _ = load_policy("escape:inf:0:0.05", cfg)
    obs[21:24] = [1.0, 0.0, 100.0]  # stuck for 100 s, nobody near: still no escape
    obs[24] = 4.0
    np.testing.assert_array_equal(never.action(obs), [0, 0, 0, 0, 0, 0, 1])
    with pytest.raises(ValueError, match="reflex_hold_s"):
        load_config(None, {"controller": {"residual_reflex_gain": 0.3, "reflex_hold_s": 0.0}})
    with pytest.raises(ValueError, match="residual_reflex_gain > 0"):
        load_config(None, {"controller": {"reflex_after_latch": True, "contact_latch_s": 0.3}})
    with pytest.raises(ValueError, match="contact_latch_s > 0"):
        load_config(None, {"controller": {"reflex_after_latch": True, "residual_reflex_gain": 0.3}})
    with pytest.raises(ValueError, match="seen_person_distance: true"):
        load_config(None, {"observation": {"seen_person_distance_max_m": 0.3}})


def test_the_suite_refuses_a_model_in_an_env_of_other_spaces():
    """The shipped model (7 entries, the seen-person slot clipped at 0.3 m) runs in its own
    env, also with longer episodes, and is refused, before any episode, elsewhere."""
    from agents.policies.loading import load_policy

    own = load_config("models/ppo_residual.yaml", {"task": {"time_limit_s": 8.0}})
    load_policy("models/ppo_residual.zip", own)
    with pytest.raises(SystemExit, match="residual_reflex_gain"):
        load_policy("models/ppo_residual.zip", load_config(None))
    with pytest.raises(SystemExit, match="seen_person_distance_max_m"):
        load_policy("models/ppo_residual.zip", load_config(own, {"observation": {"seen_person_distance_max_m": 1.0}}))


def test_the_suites_escape_spec_turns_on_the_slot_its_clearances_read():
    from agents.policies.loading import load_policy

    plain = load_config(None, {"perception": {"enabled": False}})
    rule, cfg = load_policy("escape:0.5:0:0:1.0:0.1", plain)  # near the target, clear of 0.1 m
    assert cfg.observation.seen_person_distance and (rule.near_rad, rule.near_clear_m, rule.clear_m) == (1.0, 0.1, 0.0)
    rule, cfg = load_policy("escape:0.5:0:0:0:0.1", plain)  # no near part: its clearance is unused
    assert not cfg.observation.seen_person_distance and cfg.observation.progress_memory
    rule, cfg = load_policy("escape:0.5:0:0.05:1.0", plain)  # the teacher of the shipped model
    assert cfg.observation.seen_person_distance and rule.near_clear_m == 0.05
    with pytest.raises(SystemExit, match="near clear m"):
        load_policy("escape:0.5:0:0.05:1.0:0.1:7", plain)
