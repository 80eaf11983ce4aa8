"""The impulse as a constraint: the price on each decision's impulse and the dual step."""

from __future__ import annotations

import json

import gymnasium as gym
import numpy as np
import pytest
from stable_baselines3.common.logger import configure
from stable_baselines3.common.vec_env import DummyVecEnv

import softarm_env  # noqa: F401
from agents.training.lagrangian import DualAscent, ImpulsePrice, LagrangianParams, starting_multiplier

CRASH = {
    "people": {"scenario": "hand_block", "withdrawal": {"enabled": False}},
    "task": {"start_rad": [-0.8, 0.5, 0.3], "target_rad": [0.8, 0.5, 0.3], "time_limit_s": 1.2},
    "controller": {"cforce_in_torque": False},
    "observation": {"info_level": "minimal"},
    "perception": {"enabled": False},
}


def test_the_price_takes_multiplier_times_impulse_and_the_dual_step_follows_the_excess(tmp_path):
    plain = DummyVecEnv([lambda: gym.make("SoftArmHRC-v0", config=CRASH)])
    priced = ImpulsePrice(DummyVecEnv([lambda: gym.make("SoftArmHRC-v0", config=CRASH)]), multiplier=7.0)
    plain.seed(0)
    priced.seed(0)
    plain.reset()
    priced.reset()
    total = 0.0
    for _ in range(120):
        _, r0, d0, i0 = plain.step(np.zeros((1, 6)))
        _, r1, d1, i1 = priced.step(np.zeros((1, 6)))
        assert r1[0] == pytest.approx(r0[0] - 7.0 * i0[0]["impulse_ns"], abs=1e-5)  # DummyVecEnv keeps float32 rewards
        total += i0[0]["impulse_ns"]
        if d0[0]:
            break
    assert total > 0.5 and priced.finished == [pytest.approx(total)]

    class Model:  # what the callback reads of an SB3 model
        logger = configure(None, [])
        num_timesteps = 120

        def get_env(self):
            return priced

    params = LagrangianParams(impulse_limit_ns=0.5, lr_per_ns=10.0)
    dual = DualAscent(params, tmp_path / "lagrangian.json")
    dual.init_callback(Model())
    dual.on_rollout_end()
    assert priced.multiplier == pytest.approx(7.0 + 10.0 * (total - 0.5))
    assert starting_multiplier(params, tmp_path / "lagrangian.json") == pytest.approx(priced.multiplier)  # a resume
    priced.finished = [0.0]
    priced.multiplier = 1.0
    dual.on_rollout_end()
    assert priced.multiplier == 0.0  # below the limit: lowered, never below 0
    assert json.loads((tmp_path / "lagrangian.json").read_text())["multiplier"] == 0.0


def test_the_constraint_needs_an_on_policy_learner():
    from agents.training.config import load_train_config
    from softarm_env.config import ConfigError

    with pytest.raises(ConfigError, match="on-policy"):
        load_train_config(None, {"algo": "sac", "lagrangian": {"impulse_limit_ns": 0.3}})
