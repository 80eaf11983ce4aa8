"""Warm start of a PPO residual from a teacher policy (TrainConfig.warm_start).

Before PPO's first update, the teacher (a suite policy spec such as `escape`) drives the
training envs for `steps` env steps. Its actions are cloned into the policy's mean
(behaviour cloning, mean squared error on the observations as PPO will see them), and its
discounted returns into the value function, bootstrapped where PPO bootstraps (at a time
limit, and where the rollouts stop), so that PPO starts from the teacher with a critic that
already knows what the teacher's states are worth: a first update against an untrained
critic would undo the clone. With VecNormalize, the teacher's rollouts set the observation
and return statistics, and the data is normalised with their final values. The log-std is
not trained; under gSDE the action noise also scales with the policy's features, so the
summary reports the mean action std before and after. The teacher's env steps are not
counted in the model's timesteps.

With `dagger_rounds` > 0 the clone is then corrected on its own states (DAgger, Ross et
al. 2011): each round the clone drives the envs for `dagger_steps` steps, the teacher
labels every state it visits, and the policy is fitted again on all the data so far. A
clone that copies a sharp rule (gain 0 only when stuck and clear of a seen person) drifts
into states the teacher never visits; this is where it learns what the teacher would do
there. The value targets of those rollouts are the clone's own returns.

For SAC and TQC (`warm_start_off_policy`) the teacher's transitions go into the replay
buffer as SB3 stores its own (raw observations, actions scaled to [-1, 1], the terminal
observation where an episode ended), its actions are cloned into the actor's deterministic
action, and the critic then takes `critic_steps` updates on that buffer with the actor and
the entropy coefficient held, so that the first actor update follows a critic that has seen
the teacher's states rather than an untrained one. The teacher's transitions stay in the
buffer; DAgger rounds are PPO's only.

`model` instead starts a PPO run from a saved PPO model's networks (`start_from_model`): the
same observation, the same network, and the same action entries first; entries the saved
model lacks (appended last, such as the reflex entry) start at mean `new_entry_mean` (0: the
deterministic policy is the saved one wherever a 0 entry is what it did before) with the
config's log_std_init. Its VecNormalize statistics come with it. A run so started counts its own timesteps.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydantic import Field

from agents.policies.loading import load_policy, saved_algorithm
from softarm_env.config import EnvConfig, Settings, config_to_dict


class WarmStartParams(Settings):
    """A teacher to clone before the first update ("" = no warm start)."""

    # a suite policy spec: escape[:<after s>[:<gain>[:<clear m>[:<near rad>[:<near clear m>]]]]], baseline, ...
    teacher: str = ""
    steps: int = Field(30_000, ge=100)  # env steps of the teacher's rollouts (all envs together)
    epochs: int = Field(40, ge=1)  # per fit (the first, and after each DAgger round)
    batch_size: int = Field(256, ge=8)
    learning_rate: float = Field(1e-3, gt=0.0)
    dagger_rounds: int = Field(0, ge=0, le=20)  # rounds of the clone driving, the teacher labelling
    dagger_steps: int = Field(10_000, ge=100)  # env steps per DAgger round (all envs together)
    # SAC/TQC only: critic updates on the teacher's transitions, the actor held, before learning
    critic_steps: int = Field(5_000, ge=0, le=10_000_000)
    # PPO only, instead of a teacher: a saved PPO model (.zip) whose networks the run starts from
    # (see start_from_model); "" = none
    model: str = ""
    # the mean (before clipping to [-1, 1]) of the action entries the saved model lacks
    new_entry_mean: float = Field(0.0, ge=-1.0, le=1.0)


@dataclass
class TeacherData:
    """The teacher's rollouts over T steps of n envs, flattened step-major to N = T n:
    raw observations (N, D), actions (N, 6), rewards (N,) and where each sample's return
    stops: `ends` (N,) is true at an episode's last step and at the rollouts' last step, and
    `boot` (N,) is the row in `boot_observations` (B, D) of the observation to bootstrap
    from there (-1: a terminal state, worth 0)."""

    observations: np.ndarray
    actions: np.ndarray
    rewards: np.ndarray
    ends: np.ndarray
    boot: np.ndarray
    boot_observations: np.ndarray
    n_envs: int
    episodes: int
    success_rate: float


def teacher_policy(spec: str, env_cfg: EnvConfig):
    """The teacher for `spec`; it must run in the training env's own config."""
    try:
        policy, cfg = load_policy(spec, env_cfg)
    except SystemExit as exc:
        raise ValueError(f"warm_start.teacher: {exc}") from None
    if cfg != env_cfg:
        theirs, ours = config_to_dict(cfg), config_to_dict(env_cfg)
        differ = [
            f"{part}.{key}: {ours[part].get(key)!r} in the run, {value!r} for the teacher"
            for part in theirs
            if isinstance(theirs[part], dict) and isinstance(ours.get(part), dict)
            for key, value in theirs[part].items()
            if ours[part].get(key) != value
        ] or ["see the two configs"]
        raise ValueError(
            f"warm_start.teacher {spec!r} runs in other env settings than the run's: {'; '.join(differ)} "
            "(escape needs observation.progress_memory true and controller.residual_torque cforce_gain, "
            "and with a clearance observation.seen_person_distance true)"
        )
    return policy


def collect(vec, teacher, steps: int, driver=None) -> TeacherData:
    """Run `teacher` (deterministic) in `vec`, a VecEnv, optionally a VecNormalize in
    training mode whose statistics it updates, for `steps` env steps in all. With `driver`
    (an SB3 model, deterministic, on the observations as `vec` gives them), the driver's
    actions are stepped and the teacher's are recorded as labels (DAgger)."""
    from tqdm import tqdm

    normalized = hasattr(vec, "get_original_obs")
    obs = vec.reset()
    n_envs = vec.num_envs
    seen, actions, rewards, ends, boot, boot_obs, successes = [], [], [], [], [], [], []
    desc = "teacher rollouts" if driver is None else "DAgger rollouts (the clone drives)"
    for _ in tqdm(range(max(steps // n_envs, 1)), desc=desc, unit="step", unit_scale=n_envs):
        raw = vec.get_original_obs() if normalized else obs
        action = np.asarray(teacher.predict(raw, deterministic=True)[0], dtype=np.float32).reshape(n_envs, -1)
        seen.append(np.array(raw, copy=True))
        actions.append(action)
        if driver is not None:
            action = np.asarray(driver.predict(obs, deterministic=True)[0], dtype=np.float32).reshape(n_envs, -1)
        obs, reward, done, infos = vec.step(action)
        rewards.append(vec.get_original_reward() if normalized else reward)
        ends.append(np.array(done, dtype=bool))
        row = np.full(n_envs, -1)
        for i, info in enumerate(infos):
            if done[i] and info.get("TimeLimit.truncated", False):  # PPO bootstraps a time limit
                terminal = info["terminal_observation"]  # normalised by VecNormalize (clipped at clip_obs std)
                row[i] = len(boot_obs)
                boot_obs.append(vec.unnormalize_obs(terminal) if normalized else terminal)
            if done[i]:
                successes.append(bool(info.get("is_success", False)))
        boot.append(row)
    last = vec.get_original_obs() if normalized else obs
    for i in range(n_envs):  # the rollouts stop mid-episode: bootstrap from where they stopped
        if not ends[-1][i]:
            ends[-1][i], boot[-1][i] = True, len(boot_obs)
            boot_obs.append(np.array(last[i], copy=True))
    return TeacherData(
        observations=np.concatenate(seen).astype(np.float32),
        actions=np.concatenate(actions),
        rewards=np.concatenate(rewards).astype(np.float64),
        ends=np.concatenate(ends),
        boot=np.concatenate(boot),
        boot_observations=np.array(boot_obs, dtype=np.float32).reshape(len(boot_obs), seen[0].shape[-1]),
        n_envs=n_envs,
        episodes=len(successes),
        success_rate=float(np.mean(successes)) if successes else float("nan"),
    )


def concatenate(a: TeacherData, b: TeacherData) -> TeacherData:
    """a's samples, then b's (both end with every env's return stopped, as collect leaves them)."""
    if a.n_envs != b.n_envs:
        raise ValueError(f"cannot join rollouts of {a.n_envs} and {b.n_envs} envs")
    return TeacherData(
        observations=np.concatenate([a.observations, b.observations]),
        actions=np.concatenate([a.actions, b.actions]),
        rewards=np.concatenate([a.rewards, b.rewards]),
        ends=np.concatenate([a.ends, b.ends]),
        boot=np.concatenate([a.boot, np.where(b.boot >= 0, b.boot + len(a.boot_observations), -1)]),
        boot_observations=np.concatenate([a.boot_observations, b.boot_observations]),
        n_envs=a.n_envs,
        episodes=a.episodes + b.episodes,
        success_rate=float("nan"),
    )


def discounted_returns(data: TeacherData, rewards: np.ndarray, boot_values: np.ndarray, gamma: float) -> np.ndarray:
    """Per sample, the discounted sum of `rewards` (N,) to its end, plus gamma times the
    bootstrap value there (`boot_values` (B,) for data.boot_observations; 0 at a terminal)."""
    n = data.n_envs
    r, ends, boot = rewards.reshape(-1, n), data.ends.reshape(-1, n), data.boot.reshape(-1, n)
    at_end = np.where(boot >= 0, boot_values[np.maximum(boot, 0)] if len(boot_values) else 0.0, 0.0)
    returns = np.zeros_like(r)
    g = np.zeros(n)
    for t in range(len(r) - 1, -1, -1):
        g = r[t] + gamma * np.where(ends[t], at_end[t], g)
        returns[t] = g
    return returns.reshape(-1)


def action_std(policy, obs) -> float:
    """The policy's mean action standard deviation over observations `obs` (a tensor)."""
    import torch

    with torch.no_grad():
        return float(policy.get_distribution(obs).distribution.stddev.mean())


def fit(policy, data: TeacherData, params: WarmStartParams, gamma: float, vecnorm=None, seed: int = 0) -> dict[str, float]:
    """Behaviour cloning of data.actions into the policy's mean and regression of the
    teacher's returns into its value function (SB3 ActorCriticPolicy, in place), on the
    observations and rewards normalised as `vecnorm` (a VecNormalize, or None) now does;
    the bootstrap values are refreshed every epoch. Returns the final errors and the
    action std before and after."""
    import torch

    def normalize(x: np.ndarray) -> torch.Tensor:
        return torch.as_tensor(vecnorm.normalize_obs(x) if vecnorm is not None else x, dtype=torch.float32)

    obs, boot_obs = normalize(data.observations), normalize(data.boot_observations)
    rewards = vecnorm.normalize_reward(data.rewards) if vecnorm is not None else data.rewards
    target_a = torch.as_tensor(data.actions, dtype=torch.float32)
    std_before = action_std(policy, obs)

    def targets() -> torch.Tensor:
        with torch.no_grad():
            values = policy.predict_values(boot_obs).squeeze(-1).numpy() if len(boot_obs) else np.zeros(0)
        return torch.as_tensor(discounted_returns(data, rewards, values, gamma), dtype=torch.float32)

    trained = [p for name, p in policy.named_parameters() if name != "log_std"]
    optimizer = torch.optim.Adam(trained, lr=params.learning_rate)
    generator = torch.Generator().manual_seed(seed)
    policy.set_training_mode(True)
    for _ in range(params.epochs):
        target_v = targets()
        order = torch.randperm(len(obs), generator=generator)
        for start in range(0, len(obs), params.batch_size):
            idx = order[start : start + params.batch_size]
            mean = policy.get_distribution(obs[idx]).distribution.mean
            value = policy.predict_values(obs[idx]).squeeze(-1)
            loss = torch.mean((mean - target_a[idx]) ** 2) + torch.mean((value - target_v[idx]) ** 2)
            optimizer.zero_grad()
            loss.backward()
            optimizer.step()
    policy.set_training_mode(False)
    target_v = targets()
    with torch.no_grad():
        mean = policy.get_distribution(obs).distribution.mean.clamp(-1, 1)
        value = policy.predict_values(obs).squeeze(-1)
    return {
        "action_mse": float(torch.mean((mean - target_a) ** 2)),
        "action_var": float(target_a.var()),
        "value_mse": float(torch.mean((value - target_v) ** 2)),
        "return_var": float(target_v.var()),
        "action_std_before": std_before,
        "action_std_after": action_std(policy, obs),
    }


def warm_start(model, vec, env_cfg: EnvConfig, params: WarmStartParams, gamma: float, seed: int) -> dict[str, float]:
    """Clone params.teacher into the PPO `model` (in place); a summary of what was done."""
    teacher = teacher_policy(params.teacher, env_cfg)
    data = collect(vec, teacher, params.steps)
    errors = fit(model.policy, data, params, gamma, model.get_vec_normalize_env(), seed)
    summary = {
        "teacher": params.teacher,
        "teacher_steps": len(data.actions),
        "teacher_episodes": data.episodes,
        "teacher_success_rate": data.success_rate,
        "first_fit_action_mse": errors["action_mse"],
    }
    rounds = []
    for k in range(params.dagger_rounds):
        own = collect(vec, teacher, params.dagger_steps, driver=model)
        disagreement = float(np.mean((clone_actions(model, own) - own.actions) ** 2))
        data = concatenate(data, own)
        errors = fit(model.policy, data, params, gamma, model.get_vec_normalize_env(), seed + 1 + k)
        rounds.append({"episodes": own.episodes, "success_rate": own.success_rate, "action_mse_before_fit": disagreement})
    return {**summary, "dagger_rounds": rounds, "samples": len(data.actions), **errors}


def clone_actions(model, data: TeacherData) -> np.ndarray:
    """The model's deterministic actions (N, 6) on data's raw observations (normalised as
    its VecNormalize, if any, now does)."""
    vecnorm = model.get_vec_normalize_env()
    obs = vecnorm.normalize_obs(data.observations) if vecnorm is not None else data.observations
    return np.asarray(model.predict(obs, deterministic=True)[0], dtype=np.float32).reshape(len(obs), -1)


def fill_replay_buffer(model, vec, teacher, steps: int) -> dict[str, float]:
    """Run `teacher` (deterministic, on raw observations) in `vec` for `steps` env steps in
    all and store each transition in the off-policy `model`'s replay buffer the way SB3's
    own rollouts do (model._store_transition). The teacher's steps are not counted in the
    model's timesteps. Returns the episodes that ended and their success rate."""
    from tqdm import tqdm

    normalized = model.get_vec_normalize_env() is not None
    n_envs = vec.num_envs
    model._last_obs = vec.reset()
    model._last_original_obs = vec.get_original_obs() if normalized else model._last_obs
    space = model.action_space
    successes, rounds = [], max(steps // n_envs, 1)
    for _ in tqdm(range(rounds), desc="teacher rollouts", unit="step", unit_scale=n_envs):
        raw = model._last_original_obs if normalized else model._last_obs  # as _store_transition keeps them
        action = np.asarray(teacher.predict(raw, deterministic=True)[0], dtype=np.float32)
        action = np.clip(action.reshape(n_envs, -1), space.low, space.high)
        new_obs, reward, done, infos = vec.step(action)
        model._store_transition(model.replay_buffer, model.policy.scale_action(action), new_obs, reward, done, infos)
        successes += [bool(info.get("is_success", False)) for i, info in enumerate(infos) if done[i]]
    rate = float(np.mean(successes)) if successes else float("nan")
    return {"steps": rounds * n_envs, "episodes": len(successes), "success_rate": rate}


def buffer_samples(model) -> tuple[np.ndarray, np.ndarray]:
    """The replay buffer's observations (N, D), normalised as the model's VecNormalize now
    does, and its actions (N, A) in [-1, 1]."""
    buf = model.replay_buffer
    n = buf.buffer_size if buf.full else buf.pos
    obs = buf.observations[:n].reshape(n * buf.n_envs, -1)
    vecnorm = model.get_vec_normalize_env()
    obs = vecnorm.normalize_obs(obs) if vecnorm is not None else obs
    return obs.astype(np.float32), buf.actions[:n].reshape(n * buf.n_envs, -1).astype(np.float32)


def fit_actor(model, params: WarmStartParams, seed: int = 0) -> dict[str, float]:
    """Behaviour cloning of the replay buffer's actions into the SAC/TQC actor's
    deterministic action (tanh of its mean), mean squared error, in place."""
    import torch

    obs, actions = (torch.as_tensor(x) for x in buffer_samples(model))
    actor = model.actor
    optimizer = torch.optim.Adam(actor.parameters(), lr=params.learning_rate)
    generator = torch.Generator().manual_seed(seed)
    actor.set_training_mode(True)
    for _ in range(params.epochs):
        order = torch.randperm(len(obs), generator=generator)
        for start in range(0, len(obs), params.batch_size):
            idx = order[start : start + params.batch_size]
            loss = torch.mean((actor(obs[idx], deterministic=True) - actions[idx]) ** 2)
            optimizer.zero_grad()
            loss.backward()
            optimizer.step()
    actor.set_training_mode(False)
    with torch.no_grad():
        mse = float(torch.mean((actor(obs, deterministic=True) - actions) ** 2))
    return {"action_mse": mse, "action_var": float(actions.var())}


def fit_critic(model, gradient_steps: int, batch_size: int) -> dict[str, float | None]:
    """`gradient_steps` of the model's own update (SAC/TQC `train`) with the actor's and the
    entropy coefficient's learning rates at 0, so that only the critic (and its target, by
    Polyak averaging) learns; their optimizers' state is cleared and their rates restored
    afterwards (`train` sets them from the schedule again at every call). Returns the
    critic loss of the first and the last hundred steps (None without steps). SB3 counts the
    steps in `_n_updates`, so a warm-started run's logged train/n_updates is ahead by them."""
    from stable_baselines3.common.logger import Logger

    if gradient_steps == 0:
        return {"critic_loss_first": None, "critic_loss_last": None, "critic_steps": 0}
    critic_lr = model.lr_schedule(1.0)

    def critic_only(optimizers) -> None:
        for optimizer in optimizers:
            for group in optimizer.param_groups:
                group["lr"] = critic_lr if optimizer is model.critic.optimizer else 0.0

    losses = []

    class Record(Logger):
        def record(self, key, value, exclude=None) -> None:
            if key == "train/critic_loss":
                losses.append(float(value))

    had_logger, custom = getattr(model, "_logger", None), model._custom_logger
    model._logger = Record(folder=None, output_formats=[])
    model._update_learning_rate = critic_only  # an instance attribute: shadows the method
    try:
        chunk = 100
        for done in range(0, gradient_steps, chunk):
            model.train(gradient_steps=min(chunk, gradient_steps - done), batch_size=batch_size)
    finally:
        del model._update_learning_rate
        model._logger, model._custom_logger = had_logger, custom
        held = [model.actor.optimizer] + ([model.ent_coef_optimizer] if model.ent_coef_optimizer is not None else [])
        for optimizer in held:  # their moments, gathered at lr 0 against a critic in training, dropped
            optimizer.state.clear()
            for group in optimizer.param_groups:
                group["lr"] = critic_lr
    return {"critic_loss_first": losses[0], "critic_loss_last": losses[-1], "critic_steps": gradient_steps}


def check_off_policy_warm_start(algo: str, learning_starts: int, dagger_rounds: int) -> None:
    """Raise ValueError unless a SAC/TQC warm start can run: learning at once (SB3 acts at
    random before learning_starts, so the clone would not drive) and no DAgger rounds."""
    if learning_starts:
        raise ValueError(
            f"warm_start.teacher with algo {algo!r} needs {algo}.learning_starts 0, not {learning_starts} "
            "(SB3 acts at random before it: the clone would not drive)"
        )
    if dagger_rounds:
        raise ValueError(f"warm_start.dagger_rounds {dagger_rounds}: DAgger is PPO's; with algo {algo!r} it must be 0")


def warm_start_off_policy(model, vec, env_cfg: EnvConfig, params: WarmStartParams, seed: int) -> dict[str, float | str | None]:
    """Warm start a SAC/TQC `model` (in place) from params.teacher: its transitions in the
    replay buffer, its actions cloned into the actor, the critic fitted on them."""
    check_off_policy_warm_start(type(model).__name__.lower(), model.learning_starts, params.dagger_rounds)
    teacher = teacher_policy(params.teacher, env_cfg)
    rollouts = fill_replay_buffer(model, vec, teacher, params.steps)
    actor = fit_actor(model, params, seed)
    critic = fit_critic(model, params.critic_steps, model.batch_size)
    return {
        "teacher": params.teacher,
        "teacher_steps": rollouts["steps"],
        "teacher_episodes": rollouts["episodes"],
        "teacher_success_rate": rollouts["success_rate"],
        **actor,
        **critic,
    }


# the policy's parameters whose first axis is the action's (PPO's Gaussian head)
ACTION_ROWS = ("action_net.weight", "action_net.bias", "log_std")


def start_from_model(model, vec, path, stats_path=None, n_main: int | None = None, new_entry_mean: float = 0.0) -> dict:
    """model (a new PPO) with the networks of the saved PPO model at path, and with vec a
    VecNormalize the statistics at stats_path (the model's own): every parameter copied,
    but where model's action has more entries than the saved one's, the extra rows of the
    action head (weight 0, bias new_entry_mean: that mean everywhere) and of log_std (model's own; gSDE's: its extra
    columns) are kept. n_main: the env interface's entries before the reflex entry, which a
    saved model must have all of (only the reflex entry may be new). ValueError, naming it,
    for another algorithm, observation (shape or bounds), network or action layout."""
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import VecNormalize

    if (algo := saved_algorithm(path)) != "ppo":
        raise ValueError(f"warm_start.model {path!s} is a {algo} model; a PPO run starts from a PPO model")
    saved = PPO.load(path, device="cpu")
    n_saved, n_new = saved.action_space.shape[0], model.action_space.shape[0]
    theirs, ours = saved.observation_space, model.observation_space
    same_obs = theirs.shape == ours.shape and np.allclose(theirs.low, ours.low) and np.allclose(theirs.high, ours.high)
    allowed = (n_new,) if n_main is None else (n_new, n_main)
    if not same_obs or n_saved not in allowed:
        raise ValueError(
            f"warm_start.model {path!s}: observation {theirs.shape}, {n_saved} action entries; this env's are "
            f"{ours.shape} and {n_new} (the same observation and bounds; the same actions, or all but the reflex entry)"
        )
    if saved.use_sde != model.use_sde:
        raise ValueError(f"warm_start.model {path!s}: use_sde {saved.use_sde}, the config's {model.use_sde}")
    if isinstance(vec, VecNormalize) != (stats_path is not None):
        raise ValueError(f"warm_start.model {path!s}: VecNormalize statistics {stats_path} for a VecEnv {type(vec).__name__}")
    old, new = saved.policy.state_dict(), model.policy.state_dict()
    if set(old) != set(new):
        raise ValueError(f"warm_start.model {path!s}: its policy's parameters {sorted(set(old) ^ set(new))} differ")
    for key, value in new.items():
        w = old[key]
        if w.shape == value.shape:
            new[key] = w.clone()
        elif key == "log_std" and model.use_sde and w.shape == (value.shape[0], n_saved):
            value[:, :n_saved] = w  # gSDE: (features, actions)
        elif key in ACTION_ROWS and w.shape[1:] == value.shape[1:] and w.shape[0] == n_saved:
            if key != "log_std":
                value[n_saved:] = new_entry_mean if key == "action_net.bias" else 0.0
            value[:n_saved] = w
        else:
            raise ValueError(f"warm_start.model {path!s}: {key} has shape {tuple(w.shape)}, this network {tuple(value.shape)}")
    model.policy.load_state_dict(new)
    if stats_path is not None:
        loaded = VecNormalize.load(str(stats_path), vec.venv)
        vec.obs_rms, vec.ret_rms = loaded.obs_rms, loaded.ret_rms
    return {
        "model": str(path),
        "action_entries": [n_saved, n_new],
        "new_entry_mean": new_entry_mean,
        "vecnormalize": None if stats_path is None else str(stats_path),
    }
