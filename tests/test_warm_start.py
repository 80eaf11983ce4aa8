"""Warm start of PPO from a teacher: returns of the teacher's rollouts, cloning, the run."""

import json

import gymnasium as gym
import numpy as np
import pytest
from stable_baselines3 import PPO
from stable_baselines3.common.vec_env import DummyVecEnv

from agents.training.config import load_train_config
from agents.training.warm_start import (
    TeacherData,
    WarmStartParams,
    collect,
    concatenate,
    discounted_returns,
    fit,
    teacher_policy,
)
from softarm_env.config import ConfigError, load_config


class Countdown(gym.Env):
    """Episodes of `length` steps, reward 1 per step; the observation is the step index.
    They end by termination, or by truncation (a time limit) if `truncate`."""

    observation_space = gym.spaces.Box(-10, 10, (2,), np.float32)
    action_space = gym.spaces.Box(-1, 1, (6,), np.float32)

    def __init__(self, length=4, truncate=False):
        self.length, self.truncate, self.t = length, truncate, 0

    def reset(self, *, seed=None, options=None):
        self.t = 0
        return np.array([0.0, 1.0], np.float32), {}

    def step(self, action):
        self.t += 1
        end = self.t >= self.length
        obs = np.array([self.t, 1.0], np.float32)
        return obs, 1.0, end and not self.truncate, end and self.truncate, {"is_success": not self.truncate}


class Teacher:
    def predict(self, obs, state=None, episode_start=None, deterministic=False):
        assert deterministic  # the teacher's own actions, not its exploration
        obs = np.asarray(obs)
        return np.repeat(np.tanh(obs[..., :1] - 1.5), 6, axis=-1).astype(np.float32), state


def test_collect_discounts_returns_within_episodes_and_bootstraps_where_ppo_does():
    vec = DummyVecEnv([lambda: Countdown(4), lambda: Countdown(3, truncate=True)])
    data = collect(vec, Teacher(), steps=10)  # 5 steps of each env
    assert data.episodes == 2 and data.success_rate == 0.5
    np.testing.assert_array_equal(data.observations[0::2, 0], [0, 1, 2, 3, 0])  # raw, step-major
    np.testing.assert_array_equal(data.observations[1::2, 0], [0, 1, 2, 0, 1])
    np.testing.assert_allclose(data.actions[:, 0], np.tanh(data.observations[:, 0] - 1.5), rtol=1e-6)
    # env 0: terminated at step 4 (worth 0 after), then cut off; env 1: truncated at step 3, then cut off
    values = np.arange(len(data.boot_observations)) + 10.0  # a stand-in value per bootstrap state
    returns = discounted_returns(data, data.rewards, values, gamma=0.5)
    boot_rows = {int(r): data.boot_observations[r, 0] for r in data.boot[data.boot >= 0]}
    assert sorted(boot_rows.values()) == [1.0, 2.0, 3.0]  # where env 0 and env 1 stopped, env 1's time limit
    v_cut0 = values[data.boot[8]]  # env 0's last sample, cut off
    np.testing.assert_allclose(returns[0::2], [1.875, 1.75, 1.5, 1.0, 1 + 0.5 * v_cut0])
    v_limit, v_cut1 = values[data.boot[5]], values[data.boot[9]]
    np.testing.assert_allclose(
        returns[1::2],
        [1 + 0.5 + 0.25 * (1 + 0.5 * v_limit), 1.5 + 0.25 * v_limit, 1 + 0.5 * v_limit, 1.5 + 0.25 * v_cut1, 1 + 0.5 * v_cut1],
    )


def test_collect_through_vecnormalize_keeps_raw_data_and_updates_the_statistics():
    from stable_baselines3.common.vec_env import VecNormalize

    vec = VecNormalize(DummyVecEnv([lambda: Countdown(4)]))
    data = collect(vec, Teacher(), steps=12)
    np.testing.assert_array_equal(data.observations[:, 0], [0, 1, 2, 3] * 3)  # raw, not normalised on the way
    np.testing.assert_array_equal(data.rewards, np.ones(12))
    assert vec.obs_rms.count > 10 and vec.ret_rms.count > 10  # the teacher's rollouts set the statistics


class Driver:
    """A stand-in student: always the action 0.5, which Countdown ignores."""

    def predict(self, obs, state=None, episode_start=None, deterministic=False):
        assert deterministic
        return np.full((len(obs), 6), 0.5, np.float32), state


class Recording(Countdown):
    actions: list = []

    def step(self, action):
        Recording.actions.append(np.array(action))
        return super().step(action)


def test_dagger_rollouts_step_the_drivers_actions_and_keep_the_teachers_labels():
    Recording.actions = []
    vec = DummyVecEnv([lambda: Recording(4)])
    data = collect(vec, Teacher(), steps=6, driver=Driver())
    np.testing.assert_array_equal(np.array(Recording.actions), np.full((6, 6), 0.5))  # the driver's actions ran
    np.testing.assert_allclose(data.actions[:, 0], np.tanh(data.observations[:, 0] - 1.5), rtol=1e-6)  # labels


def test_joined_rollouts_keep_each_parts_returns():
    a = collect(DummyVecEnv([lambda: Countdown(4), lambda: Countdown(3, truncate=True)]), Teacher(), steps=10)
    b = collect(DummyVecEnv([lambda: Countdown(3, truncate=True), lambda: Countdown(4)]), Teacher(), steps=8)
    both = concatenate(a, b)
    assert len(both.actions) == 18 and len(both.boot_observations) == len(a.boot_observations) + len(b.boot_observations)
    values_a = np.arange(len(a.boot_observations)) + 10.0
    values_b = np.arange(len(b.boot_observations)) + 20.0
    returns = discounted_returns(both, both.rewards, np.concatenate([values_a, values_b]), gamma=0.5)
    np.testing.assert_allclose(returns[:10], discounted_returns(a, a.rewards, values_a, gamma=0.5))
    np.testing.assert_allclose(returns[10:], discounted_returns(b, b.rewards, values_b, gamma=0.5))
    with pytest.raises(ValueError, match="1 and 2 envs"):
        concatenate(collect(DummyVecEnv([lambda: Countdown(4)]), Teacher(), steps=4), a)


def test_fit_clones_the_teachers_mean_and_its_returns():
    rng = np.random.default_rng(0)
    obs = rng.uniform(-2, 2, (2000, 2)).astype(np.float32)
    actions = Teacher().predict(obs, deterministic=True)[0]
    data = TeacherData(
        obs,
        actions,
        rewards=obs[:, 0].astype(np.float64),
        ends=np.ones(2000, bool),
        boot=np.full(2000, -1),
        boot_observations=np.zeros((0, 2), np.float32),
        n_envs=1,
        episodes=2000,
        success_rate=1.0,
    )  # one-step episodes: the return is the reward
    model = PPO("MlpPolicy", DummyVecEnv([lambda: Countdown()]), use_sde=True, policy_kwargs={"log_std_init": -3.0}, seed=0)
    errors = fit(model.policy, data, WarmStartParams(teacher="x", epochs=30, learning_rate=3e-3), gamma=0.9)
    assert errors["action_mse"] < 0.01 * errors["action_var"]  # the clone's mean is the teacher's action
    assert errors["value_mse"] < 0.02 * errors["return_var"]
    assert errors["action_std_before"] > 0 and errors["action_std_after"] > 0
    action, _ = model.predict(obs[:5], deterministic=True)
    np.testing.assert_allclose(action, actions[:5], atol=0.1)


def test_a_teacher_needs_the_runs_env_settings_and_a_known_spec():
    plain = load_config(None)
    with pytest.raises(ValueError, match="progress_memory"):
        teacher_policy("escape", plain)
    with pytest.raises(ValueError, match="warm_start.teacher"):
        teacher_policy("nonsense", plain)
    with pytest.raises(ConfigError, match="warm_start.teacher 'escape' needs algo 'ppo'"):
        load_train_config(None, {"algo": "sac", "warm_start": {"teacher": "escape"}})


@pytest.mark.slow
def test_a_warm_started_run_checks_the_clone_at_step_0(tmp_path):
    from agents.training.run import train

    cfg = load_train_config(
        "configs/train/near_target_bc.yaml",
        {
            "total_timesteps": 64,
            "eval_episodes": 2,
            "eval_per_named": 0,
            "eval_freq_steps": 10_000,
            "progress_bar": False,
            "warm_start": {"steps": 400, "epochs": 3, "dagger_rounds": 1, "dagger_steps": 200},
            "ppo": {"n_steps": 32, "batch_size": 32},
        },
    )
    train(cfg, tmp_path)
    summary = json.loads((tmp_path / "warm_start.json").read_text())
    assert summary["teacher"] == "escape:0.5:0:0.05:1.0" and summary["teacher_steps"] == 400
    assert len(summary["dagger_rounds"]) == 1 and summary["samples"] == 600  # the clone's own 200 states added
    rows = (tmp_path / "eval.csv").read_text().splitlines()
    assert rows[1].endswith("baseline") and rows[2].startswith("0,")  # the clone, checked before PPO's first update
    assert len(rows) == 4 and rows[3].startswith("64,")  # and the fine-tuned end
    from agents.policies.loading import NormalizedPolicy, load_model

    assert isinstance(load_model(tmp_path / "warm_start_model.zip"), NormalizedPolicy)  # the clone, with its statistics
