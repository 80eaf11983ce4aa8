"""Warm start from a teacher: returns of the teacher's rollouts, cloning, the run (PPO; SAC and TQC)."""

import json
import re
import warnings
from pathlib import Path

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
    fill_replay_buffer,
    fit,
    fit_actor,
    fit_critic,
    teacher_policy,
)
from softarm_env.config import ConfigError, load_config

RESULTS = Path(__file__).resolve().parents[1] / "docs" / "results" / "2026-12-24"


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
    with pytest.raises(ConfigError, match="warm_start.teacher 'escape' needs algo 'ppo', 'sac' or 'tqc'"):
        load_train_config(None, {"algo": "recurrent_ppo", "warm_start": {"teacher": "escape"}})
    with pytest.raises(ConfigError, match="warm_start.dagger_rounds 2: DAgger is PPO's"):
        load_train_config(
            None, {"algo": "sac", "warm_start": {"teacher": "escape", "dagger_rounds": 2}, "sac": {"learning_starts": 0}}
        )
    tqc = {"algo": "tqc", "warm_start": {"teacher": "escape"}, "tqc": {"learning_starts": 0}}
    assert load_train_config(None, tqc).warm_start.critic_steps == 5000


@pytest.mark.parametrize("bad", ["autox", "auto_0", "auto_-1", "auto_0_5", "auto_", "x", -0.5, True])
def test_a_bad_entropy_coefficient_is_named(bad):
    with pytest.raises(ConfigError, match=r"ent_coef " + re.escape(repr(bad)) + " must be"):
        load_train_config(None, {"algo": "sac", "sac": {"ent_coef": bad}})


def test_entropy_coefficients_are_read_as_sb3_reads_them():
    for given, read in (("auto", "auto"), ("auto_0.05", "auto_0.05"), (0.01, 0.01), ("1e-3", 0.001), (0, 0.0)):
        assert load_train_config(None, {"algo": "sac", "sac": {"ent_coef": given}}).sac.ent_coef == read


def test_an_off_policy_warm_start_needs_learning_to_start_at_once():
    with pytest.raises(ConfigError, match="sac.learning_starts 0, not 2000"):
        load_train_config(None, {"algo": "sac", "warm_start": {"teacher": "escape"}})


def test_an_old_run_configs_sac_log_std_init_is_dropped_with_a_warning():
    """Before ebe14a0 it never acted (SB3 reads it only with gSDE): dropping it keeps such a
    config's run; the warning names the value and the key that now sets it."""
    with pytest.warns(UserWarning, match=r"log_std_init -1\.5 is ignored.*initial_log_std -1\.5"):
        cfg = load_train_config(None, {"algo": "tqc", "tqc": {"log_std_init": -1.5}})
    assert cfg.tqc.initial_log_std is None
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a null is dropped without a word
        assert load_train_config(None, {"algo": "sac", "sac": {"log_std_init": None}}).sac.initial_log_std is None


def test_the_recorded_near_target_sac_run_reads_its_acting_start():
    """That run (commit ebe14a0) set the actor's noise by log_std_init; its record says so."""
    cfg = load_train_config(RESULTS / "near_target_sac_s0" / "train.yaml", {})
    assert cfg.sac.initial_log_std == -3.0


@pytest.fixture
def one_torch_thread():
    """Small networks: one torch thread (two spin against each other on a busy machine)."""
    import torch

    before = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(before)


def off_policy_model(vec, algo="sac"):
    from sb3_contrib import TQC
    from stable_baselines3 import SAC

    cls = {"sac": SAC, "tqc": TQC}[algo]
    return cls("MlpPolicy", vec, learning_starts=0, batch_size=32, seed=0, policy_kwargs={"net_arch": [32, 32]})


def test_the_teachers_transitions_are_stored_as_sb3_stores_its_own(one_torch_thread):
    from stable_baselines3.common.vec_env import VecNormalize

    vec = VecNormalize(DummyVecEnv([lambda: Countdown(4), lambda: Countdown(3, truncate=True)]))
    model = off_policy_model(vec)
    rollouts = fill_replay_buffer(model, vec, Teacher(), steps=10)
    buf = model.replay_buffer
    assert rollouts == {"steps": 10, "episodes": 2, "success_rate": 0.5} and buf.pos == 5 and model.num_timesteps == 0
    np.testing.assert_array_equal(buf.observations[:5, 0, 0], [0, 1, 2, 3, 0])  # raw, not normalised
    np.testing.assert_array_equal(buf.observations[:5, 1, 0], [0, 1, 2, 0, 1])
    # the next observation of an episode's last step is its terminal one, not the reset's
    np.testing.assert_allclose(buf.next_observations[:5, 0, 0], [1, 2, 3, 4, 1], atol=1e-5)
    np.testing.assert_allclose(buf.next_observations[:5, 1, 0], [1, 2, 3, 1, 2], atol=1e-5)
    np.testing.assert_array_equal(buf.dones[:5, 0], [0, 0, 0, 1, 0])
    np.testing.assert_array_equal(buf.timeouts[:5, 1], [0, 0, 1, 0, 0])  # a time limit is bootstrapped
    np.testing.assert_allclose(buf.actions[:5, 0, 0], np.tanh(buf.observations[:5, 0, 0] - 1.5), rtol=1e-6)
    np.testing.assert_array_equal(buf.rewards[:5], np.ones((5, 2)))  # raw rewards
    assert vec.obs_rms.count > 9  # the teacher's rollouts set the statistics


@pytest.mark.parametrize("algo", ["sac", "tqc"])
def test_off_policy_warm_start_clones_the_actor_and_fits_only_the_critic(algo, one_torch_thread):
    import torch

    vec = DummyVecEnv([lambda: Countdown(4)])
    model = off_policy_model(vec, algo)
    fill_replay_buffer(model, vec, Teacher(), steps=400)
    fitted = fit_actor(model, WarmStartParams(teacher="x", epochs=40, batch_size=64, learning_rate=3e-3))
    assert fitted["action_mse"] < 0.05 * fitted["action_var"]  # the actor's action is the teacher's
    obs = np.array([[0.0, 1.0], [2.0, 1.0], [3.0, 1.0]], np.float32)
    np.testing.assert_allclose(
        model.predict(obs, deterministic=True)[0], Teacher().predict(obs, deterministic=True)[0], atol=0.15
    )
    actor = [p.detach().clone() for p in model.actor.parameters()]
    critic = [p.detach().clone() for p in model.critic.parameters()]
    ent_coef = float(torch.exp(model.log_ent_coef.detach()))
    fitted = fit_critic(model, gradient_steps=200, batch_size=32)
    assert all(torch.equal(a, b) for a, b in zip(actor, model.actor.parameters()))  # the actor held
    assert float(torch.exp(model.log_ent_coef.detach())) == ent_coef  # and the entropy coefficient
    assert not all(torch.equal(a, b) for a, b in zip(critic, model.critic.parameters()))  # the critic learned
    assert fitted["critic_steps"] == 200 and fitted["critic_loss_last"] < fitted["critic_loss_first"]
    assert not model.actor.optimizer.state and model._custom_logger is False  # as before for learn()
    assert model.actor.optimizer.param_groups[0]["lr"] == model.lr_schedule(1.0)
    held = [p.detach().clone() for p in model.actor.parameters()]
    model.learn(16)  # and learning carries on from there, with the teacher's transitions kept
    assert model.num_timesteps == 16 and model.replay_buffer.pos == 400 + 16
    assert not all(torch.equal(a, b) for a, b in zip(held, model.actor.parameters()))  # the actor learns again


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


@pytest.mark.slow
def test_an_off_policy_warm_started_run_checks_the_clone_at_step_0(tmp_path):
    from agents.training.run import train

    cfg = load_train_config(
        "configs/train/near_target_bc.yaml",
        {
            "algo": "sac",
            "total_timesteps": 32,
            "eval_episodes": 2,
            "eval_per_named": 0,
            "eval_freq_steps": 10_000,
            "progress_bar": False,
            "warm_start": {"steps": 300, "epochs": 30, "dagger_rounds": 0, "critic_steps": 50},
            "sac": {"learning_starts": 0, "batch_size": 32, "ent_coef": "auto_0.01"},
        },
    )
    train(cfg, tmp_path)
    summary = json.loads((tmp_path / "warm_start.json").read_text())
    assert summary["teacher"] == "escape:0.5:0:0.05:1.0" and summary["teacher_steps"] == 300
    assert summary["critic_steps"] == 50 and summary["action_mse"] < 0.5 * summary["action_var"]
    rows = (tmp_path / "eval.csv").read_text().splitlines()
    assert rows[1].endswith("baseline") and rows[2].startswith("0,") and rows[3].startswith("32,")
    from stable_baselines3 import SAC

    model = SAC.load(tmp_path / "final_model.zip")
    assert float(model.ent_coef.removeprefix("auto_")) == 0.01


def test_an_off_policy_actor_starts_at_the_configured_noise(tmp_path, one_torch_thread):
    """sac.initial_log_std sets SAC/TQC's log-std layer (SB3's log_std_init acts only with
    gSDE); None keeps SB3's start."""
    import torch

    from agents.training.run import build_model

    vec = DummyVecEnv([lambda: Countdown(4)])
    obs = torch.as_tensor(np.array([[0.0, 1.0], [3.0, 1.0]], np.float32))
    for algo in ("sac", "tqc"):
        cfg = load_train_config(None, {"algo": algo, algo: {"initial_log_std": -3.0, "net_arch": [16]}})
        model = build_model(cfg, vec, tmp_path, gamma=0.9)
        _, log_std, _ = model.actor.get_action_dist_params(obs)
        np.testing.assert_allclose(log_std.detach().numpy(), -3.0)
        plain = build_model(load_train_config(None, {"algo": algo, algo: {"net_arch": [16]}}), vec, tmp_path, gamma=0.9)
        _, log_std, _ = plain.actor.get_action_dist_params(obs)
        assert np.all(np.abs(log_std.detach().numpy()) < 1.5)  # SB3's own: about 0
    with pytest.raises(ValueError, match="RL Zoo cannot start"):
        from agents.training.zoo import zoo_entry

        zoo_entry(load_train_config(None, {"algo": "sac", "sac": {"initial_log_std": -3.0}}))


@pytest.mark.parametrize("algo", ["ppo", "recurrent_ppo", "sac", "tqc"])
def test_a_resume_runs_the_configs_settings_and_refuses_another_network(tmp_path, algo, one_torch_thread, capsys):
    """A model built by build_model and saved resumes with the config's learning rate and
    discount (printed), keeps what cannot change (SAC's entropy coefficient), and refuses a
    config whose network is not the model's, naming both."""
    from agents.policies.loading import algorithm_class
    from agents.training.run import build_model, resume_settings

    section = "ppo" if algo == "recurrent_ppo" else algo
    vec = DummyVecEnv([lambda: Countdown(4)])
    small = {"net_arch": [16]} | ({"n_steps": 16, "batch_size": 16} if section == "ppo" else {"buffer_size": 1000})
    model = build_model(load_train_config(None, {"algo": algo, section: small}), vec, tmp_path, gamma=0.9)
    model.save(tmp_path / "model.zip")
    if section != "ppo":  # a new model runs its config's update frequency
        assert model.train_freq.frequency == 1 and model.gradient_steps == 1
        resume_settings(load_train_config(None, {"algo": algo, section: small}), 0.9, tmp_path / "model.zip")
        assert "train_freq" not in capsys.readouterr().out  # SB3's TrainFreq(1, step) is the config's 1
    off_policy = {"ent_coef": 0.3, "train_freq": 5, "gradient_steps": 2}
    changed = {**small, "learning_rate": 1e-5} | ({"clip_range": 0.05} if section == "ppo" else off_policy)
    cfg = load_train_config(None, {"algo": algo, section: changed})
    resumed = algorithm_class(algo).load(tmp_path / "model.zip", env=vec, **resume_settings(cfg, 0.8, tmp_path / "model.zip"))
    assert resumed.lr_schedule(0.5) == 1e-5 and resumed.gamma == 0.8
    out = capsys.readouterr().out
    assert "learning_rate" in out and "gamma 0.9 -> 0.8" in out
    if section == "ppo":
        assert resumed.clip_range(0.5) == 0.05
    else:
        assert "ent_coef stays the model's 'auto'" in out and resumed.log_ent_coef is not None
        assert "train_freq 1 -> 5" in out and resumed.train_freq.frequency == 5 and resumed.gradient_steps == 2
    other = load_train_config(None, {"algo": algo, section: {**small, "net_arch": [8]}})
    with pytest.raises(ValueError, match=r"net_arch \[16\]; the config asks for \[8\]"):
        resume_settings(other, 0.9, tmp_path / "model.zip")


class Countdown3(Countdown):
    action_space = gym.spaces.Box(-1, 1, (3,), np.float32)


class Countdown4(Countdown):
    action_space = gym.spaces.Box(-1, 1, (4,), np.float32)


class WideCountdown4(Countdown4):
    observation_space = gym.spaces.Box(-10, 10, (3,), np.float32)

    def reset(self, *, seed=None, options=None):
        return np.zeros(3, np.float32), {}

    def step(self, action):
        obs, *rest = super().step(action)
        return np.append(obs, 0.0).astype(np.float32), *rest


def test_a_run_starts_from_a_saved_models_networks_with_a_new_action_entry_at_zero(tmp_path, one_torch_thread):
    """warm_start.model: a PPO with one more action entry starts as the saved model (its
    actions on the old entries, its value, its log-std, its VecNormalize statistics), the
    new entry at mean 0 with the config's log_std_init; another observation is refused."""
    import torch
    from stable_baselines3.common.vec_env import VecNormalize

    from agents.training.run import build_model
    from agents.training.warm_start import start_from_model

    small = {"net_arch": [16], "n_steps": 16, "batch_size": 16, "log_std_init": -1.0}
    old_vec = VecNormalize(DummyVecEnv([Countdown3]))
    old = build_model(load_train_config(None, {"algo": "ppo", "ppo": small}), old_vec, tmp_path, gamma=0.9)
    old.learn(64)  # trained weights and statistics, not the initial ones
    old.save(tmp_path / "old.zip")
    old_vec.save(str(tmp_path / "old_vecnormalize.pkl"))
    vec = VecNormalize(DummyVecEnv([Countdown4]))
    cfg = load_train_config(None, {"algo": "ppo", "ppo": {**small, "log_std_init": 0.0}})
    new = build_model(cfg, vec, tmp_path, gamma=0.9)
    stats = tmp_path / "old_vecnormalize.pkl"
    summary = start_from_model(new, vec, tmp_path / "old.zip", stats, n_main=3)  # 3 increments, then the reflex
    assert summary["action_entries"] == [3, 4]
    np.testing.assert_array_equal(vec.obs_rms.mean, old_vec.obs_rms.mean)
    obs = np.array([[0.0, 1.0], [2.0, 1.0], [3.0, 1.0]], np.float32)
    a_old, _ = old.predict(obs, deterministic=True)
    a_new, _ = new.predict(obs, deterministic=True)
    np.testing.assert_allclose(a_new[:, :3], a_old, atol=1e-6)
    np.testing.assert_array_equal(a_new[:, 3], 0.0)
    with torch.no_grad():
        t = torch.as_tensor(obs)
        np.testing.assert_allclose(new.policy.predict_values(t).numpy(), old.policy.predict_values(t).numpy(), atol=1e-6)
        log_std = new.policy.log_std.numpy()
    np.testing.assert_array_equal(log_std[:3], old.policy.log_std.detach().numpy())
    assert log_std[3] == 0.0 and np.any(log_std[:3] != -1.0)  # the saved model's trained noise kept
    on = build_model(cfg, vec, tmp_path, gamma=0.9)
    start_from_model(on, vec, tmp_path / "old.zip", stats, n_main=3, new_entry_mean=1.0)  # the new entry starts on
    a_on, _ = on.predict(obs, deterministic=True)
    np.testing.assert_allclose(a_on[:, :3], a_old, atol=1e-6)
    np.testing.assert_array_equal(a_on[:, 3], 1.0)
    with pytest.raises(ValueError, match="3 action entries"):  # only the reflex entry may be new
        start_from_model(new, vec, tmp_path / "old.zip", stats)
    six = VecNormalize(DummyVecEnv([Countdown]))
    with pytest.raises(ValueError, match="3 action entries; this env's are .* and 6"):  # 3 targets are not 6 commands
        start_from_model(build_model(cfg, six, tmp_path, gamma=0.9), six, tmp_path / "old.zip", stats, n_main=6)
    with pytest.raises(ValueError, match=r"mlp_extractor.* has shape"):
        wide = build_model(load_train_config(None, {"algo": "ppo", "ppo": {**small, "net_arch": [8]}}), vec, tmp_path, 0.9)
        start_from_model(wide, vec, tmp_path / "old.zip", stats, n_main=3)
    wider = VecNormalize(DummyVecEnv([WideCountdown4]))
    with pytest.raises(ValueError, match=r"observation \(2,\).*this env's are \(3,\)"):
        start_from_model(build_model(cfg, wider, tmp_path, gamma=0.9), wider, tmp_path / "old.zip", stats, n_main=3)
    sac = build_model(
        load_train_config(None, {"algo": "sac", "sac": {"net_arch": [16], "buffer_size": 1000}}), old_vec, tmp_path, 0.9
    )
    sac.save(tmp_path / "sac.zip")
    with pytest.raises(ValueError, match="is a sac model"):
        start_from_model(new, vec, tmp_path / "sac.zip", stats, n_main=3)
    with pytest.raises(ValueError, match="needs algo 'ppo'"):
        load_train_config(None, {"algo": "sac", "warm_start": {"model": "old.zip"}})
