"""The contact physics step (sim.contact_physics_dt_s): control steps in or near contact run
at the fine step, so that the contact's peak force does not depend on the free step."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import softarm_env  # noqa: F401
from softarm_env.config import ConfigError, load_config

CRASH = {
    "people": {"scenario": "hand_block", "withdrawal": {"enabled": False}},
    "task": {"start_rad": [-0.8, 0.5, 0.3], "target_rad": [0.8, 0.5, 0.3], "time_limit_s": 1.2},
    "controller": {"cforce_in_torque": False, "stiffness": {"policy": "max"}},
    "observation": {"info_level": "minimal"},
    "perception": {"enabled": False},
}


def crash(physics_dt_s: float, contact_dt_s: float) -> tuple[float, float, int]:
    """(peak force N, impulse N s, control steps at the contact step) of the crash episode."""
    env = gym.make(
        "SoftArmHRC-v0", config=CRASH, overrides={"sim": {"physics_dt_s": physics_dt_s, "contact_physics_dt_s": contact_dt_s}}
    )
    env.reset(seed=0)
    peak, impulse, fine = 0.0, 0.0, 0
    while True:
        _, _, term, trunc, info = env.step(np.zeros(6))
        peak, impulse = max(peak, info["peak_contact_force_n"]), impulse + info["impulse_ns"]
        fine += env.unwrapped.robot.fine
        if term or trunc:
            return peak, impulse, fine


def test_the_peak_force_converges_with_the_contact_step_and_not_without_it():
    ref_peak, ref_impulse, _ = crash(0.00025, 0.0)
    peak, impulse, fine = crash(0.0025, 0.00025)
    assert ref_peak > 30.0 and fine > 0
    assert peak == pytest.approx(ref_peak, rel=0.01)
    # the free motion reaches the hand about 5 ms earlier at 2.5 ms: a little more pushing in 1.2 s
    assert impulse == pytest.approx(ref_impulse, rel=0.03)
    coarse_peak, coarse_impulse, fine = crash(0.0025, 0.0)
    assert fine == 0
    assert coarse_peak < 0.9 * ref_peak  # the per-substep peak of a coarse step reads low
    assert coarse_impulse == pytest.approx(ref_impulse, rel=0.03)  # the impulse converges either way


def test_free_motion_never_takes_the_contact_step():
    from agents.policies.baselines import BaselinePolicy

    env = gym.make("SoftArmHRCReach-v0")
    policy = BaselinePolicy(env)  # the arm moves to its target, clear of the floor
    obs, _ = env.reset(seed=0)
    for _ in range(40):
        obs, *_ = env.step(policy.predict(obs)[0])
        assert not env.unwrapped.robot.fine
        assert env.unwrapped.robot.substeps == env.unwrapped.config.sim.substeps


def test_a_contact_step_that_does_not_divide_the_control_step_is_refused_by_name():
    with pytest.raises(ConfigError, match="contact_physics_dt_s"):
        load_config(None, {"sim": {"contact_physics_dt_s": 0.0003}})
    cfg = load_config(None, {"sim": {"contact_physics_dt_s": 0.0}})
    assert cfg.sim.contact_substeps == cfg.sim.substeps


def test_a_contact_step_coarser_than_the_free_step_is_refused():
    with pytest.raises(ConfigError, match="coarser than physics_dt_s"):
        load_config(None, {"sim": {"physics_dt_s": 0.0005, "contact_physics_dt_s": 0.001}})
