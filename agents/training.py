"""Training a residual policy on SoftArmHRC-v0 with stable-baselines3: config, run folder,
vectorised envs, callbacks. `train.py` is the CLI over `train(config, run_dir)`.

A run folder holds: `train.yaml` (the training config it ran), `env.yaml` (the exact env
config, loadable as `config=`), `tb/` (TensorBoard logs), `checkpoints/`, `eval.csv` (the
checks on the suite's validation split, with paired differences against the baseline),
`selection.json`, `best_model.zip` (best on the selection rule; a run shorter than
eval_freq_steps is checked at its end, so it always exists) and `final_model.zip`; a
warm-started run also `warm_start.json` and `warm_start_model.zip` (the clone).
"""

from __future__ import annotations

import csv
import json
import os
import time
import warnings
from pathlib import Path
from typing import Any, Literal

import gymnasium as gym
import numpy as np
from pydantic import Field, model_validator

from softarm_env.config import ConfigError, EnvConfig, Settings, config_to_dict, load_config, merge, read_yaml, validate

from .cores import set_torch_threads, threads_beside
from .warm_start import WarmStartParams

ENV_ID = "softarm_env:SoftArmHRC-v0"  # importable id: SubprocVecEnv workers import the package


class PPOParams(Settings):
    # the defaults are configs/train/default.yaml's: small, KL-limited updates (README: Training)
    n_steps: int = Field(2048, ge=8)
    batch_size: int = Field(256, ge=8)
    n_epochs: int = Field(5, ge=1)
    learning_rate: float = Field(1e-4, gt=0.0)
    gamma: float = Field(0.99, gt=0.0, le=1.0)
    gae_lambda: float = Field(0.95, gt=0.0, le=1.0)
    clip_range: float = Field(0.1, gt=0.0)
    target_kl: float | None = Field(0.01, gt=0.0)  # stop an update's epochs early beyond this KL (None: never)
    ent_coef: float = Field(0.0, ge=0.0)
    # a small initial action noise: the residual starts at the baseline and explores near it
    log_std_init: float = Field(-1.5, ge=-10.0, le=2.0)
    net_arch: tuple[int, ...] = (64, 64)
    # generalised state-dependent exploration: the noise is a function of the state, so at a
    # standing (stuck) state it is a steady push rather than white noise; resampled every
    # sde_sample_freq steps (-1: once per rollout)
    use_sde: bool = False
    sde_sample_freq: int = Field(-1, ge=-1)


class SACParams(Settings):
    learning_rate: float = Field(3e-4, gt=0.0)
    buffer_size: int = Field(200_000, ge=1000)
    batch_size: int = Field(256, ge=8)
    learning_starts: int = Field(2000, ge=0)
    gamma: float = Field(0.99, gt=0.0, le=1.0)
    log_std_init: float = Field(-1.5, ge=-10.0, le=2.0)
    net_arch: tuple[int, ...] = (64, 64)


class TrainConfig(Settings):
    """One training run (`configs/train/default.yaml`)."""

    algo: Literal["ppo", "sac"] = "ppo"
    # SB3's timesteps are the env's steps: decisions, each controller.decision_steps control steps
    total_timesteps: int = Field(150_000, ge=1)
    seed: int = Field(0, ge=0)
    n_envs: int = Field(2, ge=1, le=64)
    vec_env: Literal["subproc", "dummy"] = "subproc"
    # the learner's torch threads; None: with SubprocVecEnv workers the cores they leave free
    # (at least 1: agents/cores.py), else torch's own choice
    torch_threads: int | None = Field(None, ge=1, le=256)
    # env config: a registered variant (softarm_env.variants), a YAML path ("" = defaults)
    # under the variant's preset, and overrides on top (scenario distribution, reward, ...)
    env_id: str = "SoftArmHRC-v0"
    env_config: str = ""
    env: dict[str, Any] = {}
    # > 0: the discount as a horizon in seconds, gamma = exp(-decision_dt_s / horizon_s), so a
    # change of the decision rate keeps the horizon (replaces ppo.gamma / sac.gamma); 0: those
    horizon_s: float = Field(0.0, ge=0.0, le=1e4)
    # model selection on the suite's validation split (agents/episodes.py `cases`; never the
    # test suite's seeds): eval_episodes of the training distribution plus eval_per_named of
    # each named scenario, episodes of eval_episode_s as in the suite, every eval_freq_steps
    eval_freq_steps: int = Field(25_000, ge=1)
    eval_episodes: int = Field(40, ge=0)
    eval_per_named: int = Field(1, ge=0, le=100)
    eval_episode_s: float = Field(8.0, gt=0.0, le=600.0)
    # best-model selection: the lowest mean impulse among evaluations whose success rate is
    # at least the baseline's minus this; if none, the highest success rate
    success_tolerance: float = Field(0.05, ge=0.0, le=1.0)
    # "impulse": the rule above; "success": the highest success rate among evaluations whose
    # mean impulse is at most the baseline's + IMPULSE_TIE_NS, then the lower impulse (for a
    # residual meant to succeed more often at no more impulse)
    select_by: Literal["impulse", "success"] = "impulse"
    checkpoint_freq_steps: int = Field(50_000, ge=1)
    # running mean/std normalisation of observations and rewards (SB3 VecNormalize); the
    # statistics are saved next to every model as <model>_vecnormalize.pkl
    normalize: bool = False
    ppo: PPOParams = PPOParams()
    sac: SACParams = SACParams()
    # PPO only: clone a teacher policy into the policy's mean and value before PPO's first
    # update (agents/warm_start.py); the clone is checked on the validation split at step 0
    warm_start: WarmStartParams = WarmStartParams()
    progress_bar: bool = True

    @model_validator(mode="after")
    def _some_eval_episodes(self) -> TrainConfig:
        if self.eval_episodes + self.eval_per_named == 0:
            raise ValueError("eval_episodes and eval_per_named are both 0: model selection would have no episodes")
        if self.warm_start.teacher and self.algo != "ppo":
            raise ValueError(f"warm_start.teacher {self.warm_start.teacher!r} needs algo 'ppo', not {self.algo!r}")
        return self

    def env_config_model(self) -> EnvConfig:
        """The exact env config the run trains on: the variant's preset on env_config, under
        env (raises ConfigError naming bad keys or a variant that is not registered)."""
        from softarm_env.variants import preset

        try:
            variant = preset(self.env_id)
        except ValueError as exc:
            raise ConfigError(f"env_id: {exc}") from None
        return load_config(self.env_config or None, merge(variant, self.env) or None)

    def gamma(self, env_cfg: EnvConfig) -> float:
        """The discount per decision: from horizon_s if set, else the algorithm's gamma."""
        if self.horizon_s > 0:
            decision_dt_s = env_cfg.sim.control_dt_s * env_cfg.controller.decision_steps
            return float(np.exp(-decision_dt_s / self.horizon_s))
        return self.ppo.gamma if self.algo == "ppo" else self.sac.gamma


def read_train_yaml(path: str | os.PathLike, seen: tuple[str, ...] = ()) -> dict:
    """A training config file's keys; a file with `base: <path>` (relative to the file's
    folder, symlinks resolved) is that config with this file's keys merged on top, so a
    recipe that differs from another in a few keys says only those. Other paths inside
    (env_config, scenarios_file) stay as written: relative to the working folder."""
    here = os.path.realpath(path)
    if here in seen:
        raise ConfigError(f"training config {os.fspath(path)!r} is its own base (through {' -> '.join(seen)})")
    data = read_yaml(path, "training config")
    data = {} if data is None else data
    if not isinstance(data, dict):
        raise ConfigError(f"training config {os.fspath(path)!r} is not a mapping of keys")
    if "base" not in data:
        return data
    base = data.pop("base")
    if not isinstance(base, str):
        raise ConfigError(f"training config {os.fspath(path)!r}: base must be a path, not {base!r}")
    return merge(read_train_yaml(os.path.join(os.path.dirname(here), base), seen + (here,)), data)


def load_train_config(path: str | os.PathLike | None, overrides: dict | None = None) -> TrainConfig:
    """TrainConfig from a YAML file (None = defaults) with overrides; the env config is
    checked too, so a bad config fails before training starts."""
    data = {} if path is None else read_train_yaml(path)
    if "eval_seed" in data:  # older configs: the validation split now fixes the seeds
        if data["eval_seed"] != 1_000_000:
            raise ConfigError(
                f"eval_seed = {data['eval_seed']} is no longer a setting: model selection runs the suite's "
                "validation split (agents/episodes.py SPLIT_SEEDS); remove the key"
            )
        data = {k: v for k, v in data.items() if k != "eval_seed"}
    where = f"training config {os.fspath(path)!r}" if path else "training config"
    cfg = validate(TrainConfig, merge(data, overrides or {}), where)
    cfg.env_config_model()
    return cfg


def make_vec_env(env_cfg: EnvConfig, n_envs: int, kind: str, seed: int, normalize: bool = False, gamma: float = 0.99):
    """n_envs monitored copies of the env in a Subproc- or DummyVecEnv, seeded seed, seed+1,
    ..., optionally in a VecNormalize."""
    from stable_baselines3.common.monitor import Monitor
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv, VecNormalize

    env_dict = config_to_dict(env_cfg)

    def factory():
        return Monitor(gym.make(ENV_ID, config=env_dict), info_keywords=("is_success",))

    vec = (SubprocVecEnv if kind == "subproc" and n_envs > 1 else DummyVecEnv)([factory] * n_envs)
    vec.seed(seed)
    return VecNormalize(vec, gamma=gamma, clip_obs=10.0) if normalize else vec


def stats_path(model_path: str | os.PathLike) -> Path:
    """Where the observation-normalisation statistics of a model file live."""
    p = Path(model_path)
    return p.with_name(p.stem + "_vecnormalize.pkl")


def resume_stats_path(model_path: str | os.PathLike) -> Path:
    """The VecNormalize statistics to resume `model_path` with: a checkpoint's
    (checkpoints/model_vecnormalize_<N>_steps.pkl) or a saved model's (stats_path); raises
    FileNotFoundError naming the files looked for when none exists, rather than resuming with fresh
    statistics the policy was not trained on."""
    p = Path(model_path)
    candidates = [stats_path(p)]
    if "model_" in p.name:  # a checkpoint: SB3's CheckpointCallback names its statistics so
        candidates.insert(0, p.with_name(p.name.replace("model_", "model_vecnormalize_", 1)).with_suffix(".pkl"))
    for c in candidates:
        if c.is_file():
            return c
    raise FileNotFoundError(
        f"resuming {os.fspath(p)!r} with normalize: true needs its VecNormalize statistics; "
        f"none of {[os.fspath(c) for c in candidates]} exists"
    )


class NormalizedPolicy:
    """An SB3 model fed observations normalised with saved VecNormalize statistics."""

    def __init__(self, model, stats) -> None:
        self.model, self.stats = model, stats

    def predict(self, obs, state=None, episode_start=None, deterministic=True):
        return self.model.predict(self.stats.normalize_obs(obs), state, episode_start, deterministic)


def load_model(path: str | os.PathLike):
    """A PPO or SAC model file as a policy with predict(), with its VecNormalize statistics
    (<stem>_vecnormalize.pkl) when they exist."""
    import pickle

    from stable_baselines3 import PPO, SAC

    model = None
    for algo in (PPO, SAC):
        try:
            model = algo.load(path, device="cpu")
            break
        except (KeyError, ValueError, TypeError, AttributeError):
            continue
    if model is None:
        raise ValueError(f"{path} is not a PPO or SAC model file")
    stats = stats_path(path)
    if stats.is_file():
        with stats.open("rb") as fh:
            vecnorm = pickle.load(fh)
        vecnorm.training = False
        return NormalizedPolicy(model, vecnorm)
    return model


IMPULSE_TIE_NS = 0.05  # mean impulses closer than this count as equal in model selection
# eval.csv's columns after timesteps: the suite's metrics (means over the validation episodes),
# then the paired differences against the baseline's episodes (mean and 95 % t interval)
EVAL_COLUMNS = ("success", "time_to_target_s", "impulse_ns", "peak_force_n", "contact")
PAIRED_COLUMNS = tuple(f"d_{m}_{k}" for m in ("success", "impulse_ns") for k in ("mean", "low95", "high95"))


def selection_key(
    summary: dict,
    baseline_success: float,
    tolerance: float,
    select_by: str = "impulse",
    baseline_impulse_ns: float | None = None,
) -> tuple:
    """Model selection order (larger is better) on the suite's metrics (`episodes.means`).
    select_by "impulse": first a success rate within `tolerance` of the baseline's; among
    those, the lower mean impulse (to IMPULSE_TIE_NS), then the higher success rate, then the
    shorter time to target; otherwise the higher success rate. "success": first a mean
    impulse at most baseline_impulse_ns + IMPULSE_TIE_NS; among those the higher success
    rate, then the lower impulse; otherwise the lower impulse."""
    time_key = -summary["time_to_target_s"] if np.isfinite(summary["time_to_target_s"]) else -np.inf
    if select_by not in ("impulse", "success"):
        raise ValueError(f"select_by {select_by!r} is not 'impulse' or 'success'")
    if select_by == "success":
        if baseline_impulse_ns is None:
            raise ValueError("select_by 'success' needs the baseline's mean impulse (baseline_impulse_ns)")
        if summary["impulse_ns"] > baseline_impulse_ns + IMPULSE_TIE_NS:
            return (False, -summary["impulse_ns"])
        return (True, summary["success"], -summary["impulse_ns"], time_key)
    ok = summary["success"] >= baseline_success - tolerance
    if not ok:
        return (False, summary["success"])
    time_s = summary["time_to_target_s"]
    return (
        True,
        -round(summary["impulse_ns"] / IMPULSE_TIE_NS),
        summary["success"],
        -time_s if np.isfinite(time_s) else -np.inf,
    )


def validation_cases(cfg: TrainConfig) -> list:
    """The validation episodes model selection runs (disjoint from the test suite's)."""
    from .episodes import cases

    return cases("validation", cfg.eval_episodes, cfg.eval_per_named)


class SafetyEvalCallback:
    """Every eval_freq steps: the deterministic policy on the validation episodes (the
    suite's runner and metrics); keeps the best model by `selection_key`
    (TrainConfig.select_by) and writes a row to eval.csv, with the paired differences
    against the baseline's episodes. A run that ends before its first check is checked at
    its end, so best_model.zip always exists. Built lazily as an SB3 callback (`make`)."""

    @staticmethod
    def make(env_cfg: EnvConfig, cfg: TrainConfig, run_dir: Path, check_at_start: bool = False):
        from stable_baselines3.common.callbacks import BaseCallback

        from .baselines import BaselinePolicy
        from .episodes import evaluate, means, paired_differences

        def check(policy, name: str) -> list[dict]:
            return evaluate(policy, env_cfg, validation_cases(cfg), name, cfg.eval_episode_s, progress=False)

        class _Callback(BaseCallback):
            def _on_training_start(self) -> None:
                self.selection = run_dir / "selection.json"
                self.csv = run_dir / "eval.csv"
                f = cfg.eval_freq_steps
                self.next_eval = (self.model.num_timesteps // f + 1) * f
                self.checked_at = -1  # the step count of this run's last check
                if self.selection.exists():  # resumed: the baseline and the best so far carry over
                    saved = json.loads(self.selection.read_text())
                    if "baseline_episodes" in saved:
                        self.baseline_rows, self.best = saved["baseline_episodes"], saved.get("best_summary")
                        self.baseline = means(self.baseline_rows)
                        return
                    warnings.warn(
                        f"{self.selection} is from an older version (other metrics): the baseline is checked again "
                        "and the next check becomes the best model",
                        UserWarning,
                    )
                self.baseline_rows = check(BaselinePolicy(env_cfg), "baseline")
                self.baseline, self.best = means(self.baseline_rows), None
                self._save_selection()
                with self.csv.open("w", newline="") as fh:
                    w = csv.writer(fh)
                    w.writerow(["timesteps", "control_steps", *EVAL_COLUMNS, *PAIRED_COLUMNS, "wall_s", "best"])
                    w.writerow([0, 0, *self._row(self.baseline_rows), round(time.time() - T0, 1), "baseline"])
                if check_at_start:  # a warm-started model: its starting point is a candidate too
                    self._check()

            def _save_selection(self) -> None:
                data = {"baseline": self.baseline, "best_summary": self.best, "baseline_episodes": self.baseline_rows}
                self.selection.write_text(json.dumps(data, default=float))

            def _row(self, rows: list[dict]) -> list:
                s = means(rows)
                d = paired_differences(rows, self.baseline_rows)
                paired = [getattr(d[m], k) for m in ("success", "impulse_ns") for k in ("mean", "low", "high")]
                return [round(float(s[m]), 5) for m in EVAL_COLUMNS] + [round(float(x), 5) for x in paired]

            def _on_step(self) -> bool:
                if self.num_timesteps >= self.next_eval:
                    self.next_eval += cfg.eval_freq_steps
                    self._check()
                return True

            def _check(self) -> None:
                vecnorm = self.model.get_vec_normalize_env()
                policy = self.model if vecnorm is None else NormalizedPolicy(self.model, vecnorm)
                rows = check(policy, f"check at {self.num_timesteps}")
                s = means(rows)
                self.checked_at = self.num_timesteps

                def key(summary: dict) -> tuple:
                    return selection_key(
                        summary, self.baseline["success"], cfg.success_tolerance, cfg.select_by, self.baseline["impulse_ns"]
                    )

                better = self.best is None or key(s) > key(self.best)
                if better:
                    self.best = {**s, "timesteps": self.num_timesteps}
                    self.model.save(run_dir / "best_model.zip")
                    if vecnorm is not None:
                        vecnorm.save(stats_path(run_dir / "best_model.zip"))
                    self._save_selection()
                for name, value in s.items():
                    self.logger.record(f"validation/{name}", value)
                with self.csv.open("a", newline="") as fh:
                    csv.writer(fh).writerow(
                        [
                            self.num_timesteps,
                            self.num_timesteps * env_cfg.controller.decision_steps,
                            *self._row(rows),
                            round(time.time() - T0, 1),
                            "yes" if better else "",
                        ]
                    )

            def _on_training_end(self) -> None:
                # shorter than eval_freq_steps, or trained on after a check at the start: check the end
                if not (run_dir / "best_model.zip").is_file() or 0 <= self.checked_at < self.num_timesteps:
                    self._check()

        return _Callback()


T0 = time.time()


def learner_threads(cfg: TrainConfig) -> int | None:
    """The learner's torch threads (TrainConfig.torch_threads; None: torch's own choice)."""
    if cfg.torch_threads is not None:
        return cfg.torch_threads
    if cfg.vec_env == "subproc" and cfg.n_envs > 1:
        return threads_beside(cfg.n_envs)
    return None


def build_model(cfg: TrainConfig, vec, run_dir: Path, gamma: float):
    """A new PPO or SAC model on `vec` logging to run_dir/tb, discounting by gamma per decision."""
    from stable_baselines3 import PPO, SAC

    tb = str(run_dir / "tb")
    if cfg.algo == "ppo":
        p = cfg.ppo
        return PPO(
            "MlpPolicy",
            vec,
            n_steps=p.n_steps,
            batch_size=p.batch_size,
            n_epochs=p.n_epochs,
            learning_rate=p.learning_rate,
            gamma=gamma,
            gae_lambda=p.gae_lambda,
            clip_range=p.clip_range,
            target_kl=p.target_kl,
            ent_coef=p.ent_coef,
            use_sde=p.use_sde,
            sde_sample_freq=p.sde_sample_freq,
            seed=cfg.seed,
            device="cpu",
            tensorboard_log=tb,
            verbose=0,
            policy_kwargs={"net_arch": list(p.net_arch), "log_std_init": p.log_std_init},
        )
    p = cfg.sac
    return SAC(
        "MlpPolicy",
        vec,
        learning_rate=p.learning_rate,
        buffer_size=p.buffer_size,
        batch_size=p.batch_size,
        learning_starts=p.learning_starts,
        gamma=gamma,
        seed=cfg.seed,
        device="cpu",
        tensorboard_log=tb,
        verbose=0,
        policy_kwargs={"net_arch": list(p.net_arch), "log_std_init": p.log_std_init},
    )


def prepare_run_dir(run_dir: Path, overwrite: bool, resume: bool) -> None:
    """Create the run folder; refuse an existing one unless overwrite (or resuming it)."""
    if run_dir.exists() and not run_dir.is_dir():
        raise FileExistsError(f"run folder {run_dir} is a file, not a folder")
    if run_dir.exists() and any(run_dir.iterdir()) and not (overwrite or resume):
        raise FileExistsError(f"run folder {run_dir} exists; pass --overwrite to replace it or --resume a checkpoint in it")
    if overwrite and run_dir.exists() and any(run_dir.iterdir()) and not resume:
        if not (run_dir / "train.yaml").is_file():
            raise FileExistsError(f"{run_dir} is not a run folder (no train.yaml); not deleting it")
        import shutil

        shutil.rmtree(run_dir)
    run_dir.mkdir(parents=True, exist_ok=True)


def train(cfg: TrainConfig, run_dir: Path, resume: str | os.PathLike | None = None) -> Path:
    """Train; returns the path of the final model. Saves the configs first, so a run that
    is stopped can be resumed from its latest checkpoint."""
    from stable_baselines3 import PPO, SAC
    from stable_baselines3.common.callbacks import CallbackList, CheckpointCallback

    env_cfg = write_run_configs(cfg, run_dir)
    gamma = cfg.gamma(env_cfg)
    threads_before = set_torch_threads(learner_threads(cfg))  # restored at the end
    vec = make_vec_env(env_cfg, cfg.n_envs, cfg.vec_env, cfg.seed, cfg.normalize, gamma)
    try:
        if resume is not None:
            if cfg.normalize:
                from stable_baselines3.common.vec_env import VecNormalize

                vec = VecNormalize.load(str(resume_stats_path(resume)), vec.venv)
            model = (PPO if cfg.algo == "ppo" else SAC).load(
                resume, env=vec, device="cpu", tensorboard_log=str(run_dir / "tb")
            )
            buffer = Path(str(resume).replace("model_", "model_replay_buffer_").replace(".zip", ".pkl"))
            if cfg.algo == "sac" and buffer.is_file():
                model.load_replay_buffer(buffer)
        else:
            model = build_model(cfg, vec, run_dir, gamma)
            if cfg.warm_start.teacher:
                from .warm_start import warm_start

                summary = warm_start(model, vec, env_cfg, cfg.warm_start, gamma, cfg.seed)
                (run_dir / "warm_start.json").write_text(json.dumps(summary, indent=1))
                model.save(run_dir / "warm_start_model.zip")  # the clone, before PPO's first update
                if cfg.normalize:
                    vec.save(stats_path(run_dir / "warm_start_model.zip"))
                print(f"warm start from {cfg.warm_start.teacher!r}: {summary}")
        per_env = max(cfg.checkpoint_freq_steps // cfg.n_envs, 1)
        callbacks = CallbackList(
            [
                CheckpointCallback(
                    per_env,
                    str(run_dir / "checkpoints"),
                    name_prefix="model",
                    save_replay_buffer=cfg.algo == "sac",
                    save_vecnormalize=cfg.normalize,
                ),
                SafetyEvalCallback.make(env_cfg, cfg, run_dir, check_at_start=resume is None and bool(cfg.warm_start.teacher)),
            ]
        )
        remaining = cfg.total_timesteps - (model.num_timesteps if resume is not None else 0)
        model.learn(
            total_timesteps=max(remaining, 1),
            callback=callbacks,
            progress_bar=cfg.progress_bar,
            reset_num_timesteps=resume is None,
            tb_log_name=cfg.algo,
        )
        final = run_dir / "final_model.zip"
        model.save(final)
        if cfg.normalize:
            vec.save(stats_path(final))
    finally:
        vec.close()
        set_torch_threads(threads_before)
    return final


def write_run_configs(cfg: TrainConfig, run_dir: Path) -> EnvConfig:
    """run_dir/train.yaml and run_dir/env.yaml (the exact configs of the run); returns the env config."""
    import yaml

    env_cfg = cfg.env_config_model()
    (run_dir / "train.yaml").write_text(yaml.safe_dump(cfg.model_dump(mode="json"), sort_keys=False))
    (run_dir / "env.yaml").write_text(
        "# the exact env config of this run: gym.make('SoftArmHRC-v0', config='env.yaml')\n"
        + yaml.safe_dump(config_to_dict(env_cfg), sort_keys=False)
    )
    return env_cfg


OLD_EVAL_NAMES = {"success_rate": "success", "mean_impulse_ns": "impulse_ns"}  # eval.csv before the validation split


def control_steps(row: dict) -> int:
    """An eval.csv row's training budget in control steps (older files: their timesteps)."""
    return int(row.get("control_steps") or row["timesteps"])


def plot_run(run_dir: Path, out: Path | None = None) -> Path:
    """learning_curve.png of a run: the validation checks (success rate, mean impulse, time
    to target) against training steps, the baseline as a dashed line."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = [{OLD_EVAL_NAMES.get(k, k): v for k, v in r.items()} for r in csv.DictReader((Path(run_dir) / "eval.csv").open())]
    base = next(r for r in rows if r["best"] == "baseline")
    rows = [r for r in rows if r["best"] != "baseline"]
    steps = [control_steps(r) for r in rows]
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.6))
    time_key = "time_to_target_s" if "time_to_target_s" in base else "mean_time_s"
    for ax, key, label in zip(
        axes,
        ("success", "impulse_ns", time_key),
        ("success rate", "mean impulse (N s)", "time to target (s)" if time_key == "time_to_target_s" else "episode time (s)"),
    ):
        ax.plot(steps, [float(r[key]) for r in rows], "o-", label="residual policy")
        ax.axhline(float(base[key]), ls="--", color="k", label="baseline")
        best = [(control_steps(r), float(r[key])) for r in rows if r["best"] == "yes"]
        if best:
            ax.plot(*best[-1], "r*", ms=12, label="best model")
        ax.set_xlabel("training control steps")
        ax.set_title(label)
    axes[0].legend(fontsize=8)
    fig.suptitle(f"validation checks of {run_dir}")
    fig.tight_layout()
    out = out or Path(run_dir) / "learning_curve.png"
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


def seed_table(run_dirs: list[Path]) -> tuple[list[int], dict[str, float], dict[str, np.ndarray]]:
    """(steps every run has checked, the baseline's values, metric -> (runs, steps) array)
    of the eval.csv files of runs of one recipe (success and impulse_ns)."""
    if not run_dirs:
        raise ValueError("plot_seeds needs at least one run folder")
    runs = []
    for run_dir in run_dirs:
        path = Path(run_dir) / "eval.csv"
        if not path.is_file():
            raise FileNotFoundError(f"{path}: no eval.csv (has the run made its first check?)")
        runs.append(list(csv.DictReader(path.open())))
    base_row = next((r for r in runs[0] if r["best"] == "baseline"), None)
    if base_row is None:
        raise ValueError(f"{Path(run_dirs[0]) / 'eval.csv'}: no baseline row (the run's first line of checks)")
    by_step = [{control_steps(r): r for r in rows if r["best"] != "baseline"} for rows in runs]
    steps = sorted(set.intersection(*(set(b) for b in by_step)))
    keys = ("success", "impulse_ns")
    table = {k: np.array([[float(b[s][k]) for s in steps] for b in by_step]).reshape(len(runs), len(steps)) for k in keys}
    return steps, {k: float(base_row[k]) for k in keys}, table


def plot_seeds(run_dirs: list[Path], out: Path, title: str = "") -> Path:
    """Learning curves of runs of one recipe with different seeds: per validation check, the
    mean over seeds of the success rate and of the mean impulse, a band from the lowest to
    the highest seed, and the baseline's value (the same validation episodes in every run)
    as a dashed line. Checks are matched by their step count; a step that not every run has
    reached is left out."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    steps, base, table = seed_table(run_dirs)
    n = len(run_dirs)
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.6))
    for ax, key, label in zip(axes, ("success", "impulse_ns"), ("success rate", "mean impulse (N s)")):
        values = table[key]
        ax.axhline(base[key], ls="--", color="k", label="baseline")
        if steps:
            ax.fill_between(steps, values.min(0), values.max(0), alpha=0.25, label=f"lowest-highest of {n} seeds")
            ax.plot(steps, values.mean(0), "o-", label=f"mean of {n} seeds")
        ax.set_xlabel("training control steps")
        ax.set_title(f"validation {label}")
    axes[0].legend(fontsize=8)
    fig.suptitle(title or f"validation checks of {', '.join(str(d) for d in run_dirs)}", fontsize=9)
    fig.tight_layout()
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


def main(argv: list[str] | None = None) -> Path:
    """`python -m agents.training curves RUN [RUN ...] --out PNG`: plot_seeds of the runs."""
    import argparse

    parser = argparse.ArgumentParser(description="learning curves of one recipe's seeds (mean and band)")
    parser.add_argument("command", choices=("curves",))
    parser.add_argument("runs", nargs="+", type=Path, help="run folders (each with eval.csv)")
    parser.add_argument("--out", type=Path, required=True, help="the PNG to write")
    parser.add_argument("--title", default="")
    parser.add_argument("--overwrite", action="store_true")
    args = parser.parse_args(argv)
    if args.out.exists() and not args.overwrite:
        raise SystemExit(f"refusing to overwrite {args.out}; pass --overwrite")
    try:
        out = plot_seeds(args.runs, args.out, args.title)
    except (FileNotFoundError, ValueError) as exc:
        raise SystemExit(str(exc)) from None
    print(f"wrote {out}")
    return out


if __name__ == "__main__":
    main()
