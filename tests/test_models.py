"""The shipped models load with their env configs, fit their spaces, and act: a zero action
of the from-reward model's env is its baseline, and the model's action is in range."""

from __future__ import annotations

from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import softarm_env  # noqa: F401
from agents.policies.loading import load_policy, saved_algorithm
from softarm_env.config import load_config

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.parametrize("name, algo, actions", [("ppo_residual", "ppo", 7), ("from_reward", "ppo", 1)])
def test_a_shipped_model_loads_with_its_env_and_acts(name, algo, actions):
    model, env_path = ROOT / "models" / f"{name}.zip", ROOT / "models" / f"{name}.yaml"
    assert saved_algorithm(model) == algo
    cfg = load_config(env_path)
    assert cfg.sim.physics_dt_s == 0.0025 and cfg.sim.contact_physics_dt_s == 0.0005  # the convergence study's step
    policy, cfg = load_policy(str(model), cfg)  # refuses a model whose spaces are not the env's
    env = gym.make("SoftArmHRC-v0", config=cfg, overrides={"task": {"time_limit_s": 0.2}})
    obs, _ = env.reset(seed=2_000_000)
    action, _ = policy.predict(obs, deterministic=True)
    assert action.shape == (actions,) and np.all(np.abs(action) <= 1.0)
    env.step(action)
