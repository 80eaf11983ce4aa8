"""Training a policy on a SoftArmHRC variant with stable-baselines3 (or sb3-contrib): run folder,
vectorised envs, model selection, callbacks. `train.py` is the CLI over `train(config, run_dir)`
(the config: agents/training/config.py).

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

import gymnasium as gym
import numpy as np

from agents.evaluation.episodes import cases, evaluate, means, paired_differences
from agents.policies.baselines import BaselinePolicy
from agents.policies.cores import set_torch_threads, threads_beside
from agents.policies.loading import NormalizedPolicy, algorithm_class, stats_path
from softarm_env.action import INTERFACE_SIZES
from softarm_env.config import EnvConfig, config_to_dict
from softarm_env.files import save_atomically, write_text_atomically

from .config import OFF_POLICY, TrainConfig
from .lagrangian import DualAscent, ImpulsePrice, starting_multiplier
from .warm_start import start_from_model, warm_start, warm_start_off_policy

ENV_ID = "softarm_env:SoftArmHRC-v0"  # importable id: SubprocVecEnv workers import the package


def make_vec_env(
    env_cfg: EnvConfig,
    n_envs: int,
    kind: str,
    seed: int,
    normalize: bool = False,
    gamma: float = 0.99,
    impulse_price: float | None = None,
):
    """n_envs monitored copies of the env in a Subproc- or DummyVecEnv, seeded seed, seed+1,
    ..., with the impulse priced at impulse_price (a Lagrange multiplier; None: no price),
    optionally in a VecNormalize."""
    from stable_baselines3.common.monitor import Monitor
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv, VecNormalize

    env_dict = config_to_dict(env_cfg)

    def factory():
        return Monitor(gym.make(ENV_ID, config=env_dict), info_keywords=("is_success",))

    vec = (SubprocVecEnv if kind == "subproc" and n_envs > 1 else DummyVecEnv)([factory] * n_envs)
    vec.seed(seed)
    if impulse_price is not None:
        vec = ImpulsePrice(vec, impulse_price)
    return VecNormalize(vec, gamma=gamma, clip_obs=10.0) if normalize else vec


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
                save_atomically(lambda tmp: Path(tmp).write_text(json.dumps(data, default=float)), self.selection)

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
                    save_model(self.model, run_dir / "best_model.zip", vecnorm)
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


def algorithm_settings(cfg: TrainConfig, gamma: float) -> dict:
    """cfg.algo's constructor settings from its config section, discounting by gamma per
    decision: the one place a new model and a resumed one take them from."""
    p = cfg.algo_params()
    if cfg.algo in ("ppo", "recurrent_ppo"):
        return {
            "n_steps": p.n_steps,
            "batch_size": p.batch_size,
            "n_epochs": p.n_epochs,
            "learning_rate": p.learning_rate,
            "gae_lambda": p.gae_lambda,
            "clip_range": p.clip_range,
            "target_kl": p.target_kl,
            "ent_coef": p.ent_coef,
            "use_sde": p.use_sde,
            "sde_sample_freq": p.sde_sample_freq,
            "gamma": gamma,
            "policy_kwargs": {"net_arch": list(p.net_arch), "log_std_init": p.log_std_init},
        }
    policy_kwargs = {"net_arch": list(p.net_arch)}
    extra = {}
    if cfg.algo == "tqc":
        policy_kwargs |= {"n_quantiles": p.n_quantiles, "n_critics": p.n_critics}
        extra = {"top_quantiles_to_drop_per_net": p.top_quantiles_to_drop_per_net}
    return {
        "learning_rate": p.learning_rate,
        "buffer_size": p.buffer_size,
        "batch_size": p.batch_size,
        "learning_starts": p.learning_starts,
        "train_freq": p.train_freq,
        "gradient_steps": p.gradient_steps,
        "ent_coef": p.ent_coef,
        "gamma": gamma,
        "policy_kwargs": policy_kwargs,
        **extra,
    }


# what a resumed model keeps of its own, whatever the config says: the noise's form (PPO's gSDE),
# the replay buffer's size and the entropy coefficient's learned state (SAC, TQC)
KEPT_ON_RESUME = ("use_sde", "sde_sample_freq", "buffer_size", "ent_coef")


def _differs(old, new) -> bool:
    if isinstance(old, (int, float)) and isinstance(new, (int, float)) and not isinstance(old, bool):
        return not np.isclose(old, new, rtol=1e-9, atol=0.0)
    return old != new


def resume_settings(cfg: TrainConfig, gamma: float, model_path: str | os.PathLike) -> dict:
    """The settings a resume of model_path takes from cfg, as keyword arguments of SB3's `load`
    (the learning rate, the update's size and clipping, the discount, ...): so a config that
    lowers the learning rate for a fine-tune is what the fine-tune runs. Prints those that
    differ from the model's, and those of KEPT_ON_RESUME the model keeps (PPO's ent_coef is
    the config's). Refuses a config whose network is not the model's."""
    from stable_baselines3.common.save_util import load_from_zip_file

    keep = KEPT_ON_RESUME if cfg.algo in OFF_POLICY else KEPT_ON_RESUME[:2]
    wanted = algorithm_settings(cfg, gamma)
    saved, _, _ = load_from_zip_file(model_path, load_data=True, device="cpu")
    saved = saved or {}
    network = saved.get("policy_kwargs", {})
    for key, value in wanted.pop("policy_kwargs").items():  # SB3 adds keys of its own (use_sde): compare ours
        old = network.get(key)
        if isinstance(old, (list, tuple)) and isinstance(value, (list, tuple)):
            old, value = list(old), list(value)
        if old is not None and _differs(old, value):
            raise ValueError(
                f"{model_path} has policy {key} {old!r}; the config asks for {value!r}: a resume cannot change the network"
            )
    settings = {}
    for key, value in wanted.items():
        old = saved.get(key)
        old = old(1.0) if callable(old) else old  # a schedule at the start of training
        old = getattr(old, "frequency", old)  # SB3 keeps train_freq as TrainFreq(frequency, unit)
        if key in keep:
            if old is not None and _differs(old, value):
                print(f"resume: {key} stays the model's {old!r} (the config's {value!r} cannot change on a resume)")
            continue
        if _differs(old, value):
            print(f"resume: {key} {old!r} -> {value!r} (the config's)")
        settings[key] = value
    return settings


def build_model(cfg: TrainConfig, vec, run_dir: Path, gamma: float):
    """A new model of cfg.algo on `vec` logging to run_dir/tb, discounting by gamma per decision."""
    cls = algorithm_class(cfg.algo)
    common = {"seed": cfg.seed, "device": "cpu", "tensorboard_log": str(run_dir / "tb"), "verbose": 0}
    policy = "MlpLstmPolicy" if cfg.algo == "recurrent_ppo" else "MlpPolicy"
    model = cls(policy, vec, **algorithm_settings(cfg, gamma), **common)
    if cfg.algo in OFF_POLICY and cfg.algo_params().initial_log_std is not None:
        start_log_std(model.actor, cfg.algo_params().initial_log_std)
    return model


def start_log_std(actor, log_std: float) -> None:
    """A SAC/TQC actor's log-std layer made the constant log_std (weights 0, bias log_std), in
    place: every state starts with action std exp(log_std) before the tanh."""
    import torch

    with torch.no_grad():
        actor.log_std.weight.zero_()
        actor.log_std.bias.fill_(log_std)


def save_model(model, path: Path, vecnorm=None) -> Path:
    """The model (and its VecNormalize statistics beside it, written first), each atomically."""
    if vecnorm is not None:
        save_atomically(vecnorm.save, stats_path(path))
    return save_atomically(model.save, path)


def checkpoint_callback(save_freq: int, folder: Path, replay_buffer: bool, vecnormalize: bool):
    """SB3's CheckpointCallback, writing each file atomically and the model last, so that a
    checkpoint's model file exists only once its statistics and replay buffer do."""
    from stable_baselines3.common.callbacks import CheckpointCallback

    class AtomicCheckpoint(CheckpointCallback):
        def _on_step(self) -> bool:
            if self.n_calls % self.save_freq == 0:
                vec = self.model.get_vec_normalize_env()
                if self.save_replay_buffer and getattr(self.model, "replay_buffer", None) is not None:
                    path = Path(self._checkpoint_path("replay_buffer_", extension="pkl"))
                    save_atomically(self.model.save_replay_buffer, path)
                if self.save_vecnormalize and vec is not None:
                    save_atomically(vec.save, Path(self._checkpoint_path("vecnormalize_", extension="pkl")))
                save_atomically(self.model.save, Path(self._checkpoint_path(extension="zip")))
            return True

    return AtomicCheckpoint(
        save_freq, str(folder), name_prefix="model", save_replay_buffer=replay_buffer, save_vecnormalize=vecnormalize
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
    from stable_baselines3.common.callbacks import CallbackList

    gamma = cfg.gamma(cfg.env_config_model())
    settings = resume_settings(cfg, gamma, resume) if resume is not None else {}  # refuses before anything is written
    # a resumed run keeps the model it started from on record (not re-read: it may be gone)
    start_stats = check_start_model(cfg) if resume is None else None
    if resume is not None:
        cfg = started_from(cfg, run_dir)
    env_cfg = write_run_configs(cfg, run_dir)
    threads_before = set_torch_threads(learner_threads(cfg))  # restored at the end
    lagrangian, state = cfg.lagrangian, run_dir / "lagrangian.json"
    price = starting_multiplier(lagrangian, state) if lagrangian.impulse_limit_ns > 0 else None
    vec = make_vec_env(env_cfg, cfg.n_envs, cfg.vec_env, cfg.seed, cfg.normalize, gamma, price)
    try:
        if resume is not None:
            if cfg.normalize:
                from stable_baselines3.common.vec_env import VecNormalize

                vec = VecNormalize.load(str(resume_stats_path(resume)), vec.venv)
                vec.gamma = gamma  # the return normalisation discounts as the config does
            model = algorithm_class(cfg.algo).load(
                resume, env=vec, device="cpu", tensorboard_log=str(run_dir / "tb"), **settings
            )
            name = Path(resume).name  # a checkpoint's replay buffer: model_replay_buffer_<N>_steps.pkl beside it
            buffer = Path(resume).with_name(name.replace("model_", "model_replay_buffer_", 1)).with_suffix(".pkl")
            if cfg.algo in OFF_POLICY and buffer.is_file():
                model.load_replay_buffer(buffer)
            elif cfg.algo in OFF_POLICY:
                warnings.warn(f"resuming {resume} without a replay buffer: {buffer} does not exist", UserWarning)
        else:
            model = build_model(cfg, vec, run_dir, gamma)
            if cfg.warm_start.model:
                n_main = INTERFACE_SIZES[env_cfg.controller.action_interface]
                summary = start_from_model(
                    model, vec, cfg.warm_start.model, start_stats, n_main, cfg.warm_start.new_entry_mean
                )
                write_text_atomically(run_dir / "warm_start.json", json.dumps(summary, indent=1))
                print(f"networks from {cfg.warm_start.model}: {summary}")
            if cfg.warm_start.teacher:
                if cfg.algo in OFF_POLICY:
                    summary = warm_start_off_policy(model, vec, env_cfg, cfg.warm_start, cfg.seed)
                else:
                    summary = warm_start(model, vec, env_cfg, cfg.warm_start, gamma, cfg.seed)
                write_text_atomically(run_dir / "warm_start.json", json.dumps(summary, indent=1))
                # the clone, before the first update
                save_model(model, run_dir / "warm_start_model.zip", vec if cfg.normalize else None)
                print(f"warm start from {cfg.warm_start.teacher!r}: {summary}")
        per_env = max(cfg.checkpoint_freq_steps // cfg.n_envs, 1)
        callbacks = CallbackList(
            [
                checkpoint_callback(per_env, run_dir / "checkpoints", cfg.algo in OFF_POLICY, cfg.normalize),
                SafetyEvalCallback.make(
                    env_cfg,
                    cfg,
                    run_dir,
                    check_at_start=resume is None and bool(cfg.warm_start.teacher or cfg.warm_start.model),
                ),
                *([DualAscent(lagrangian, state)] if price is not None else []),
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
        final = save_model(model, run_dir / "final_model.zip", vec if cfg.normalize else None)
    finally:
        vec.close()
        set_torch_threads(threads_before)
    return final


def check_start_model(cfg: TrainConfig) -> Path | None:
    """The VecNormalize statistics of cfg's warm_start.model (None without normalize or a
    model); ValueError unless it has those its normalize asks for: VecNormalize's beside it
    with normalize: true (FileNotFoundError naming the files looked for), none with false."""
    model = cfg.warm_start.model
    if not model:
        return None
    if cfg.normalize:
        return resume_stats_path(model)
    if stats_path(model).is_file():
        raise ValueError(
            f"warm_start.model {model} was trained on VecNormalize statistics ({stats_path(model)}); "
            "this config has normalize: false"
        )
    return None


def started_from(cfg: TrainConfig, run_dir: Path) -> TrainConfig:
    """cfg with the warm_start.model that run_dir's train.yaml records, so that a resumed run
    still says which model its networks started from."""
    import yaml

    saved = run_dir / "train.yaml"
    if cfg.warm_start.model or not saved.is_file():
        return cfg
    model = ((yaml.safe_load(saved.read_text()) or {}).get("warm_start") or {}).get("model", "")
    return cfg.model_copy(update={"warm_start": cfg.warm_start.model_copy(update={"model": model})}) if model else cfg


def write_run_configs(cfg: TrainConfig, run_dir: Path) -> EnvConfig:
    """run_dir/train.yaml and run_dir/env.yaml (the exact configs of the run); returns the env config."""
    import yaml

    env_cfg = cfg.env_config_model()
    write_text_atomically(run_dir / "train.yaml", yaml.safe_dump(cfg.model_dump(mode="json"), sort_keys=False))
    write_text_atomically(
        run_dir / "env.yaml",
        "# the exact env config of this run: gym.make('SoftArmHRC-v0', config='env.yaml')\n"
        + yaml.safe_dump(config_to_dict(env_cfg), sort_keys=False),
    )
    return env_cfg
