"""A training run's config: `TrainConfig` (algorithm, budget, env, model selection, warm
start; `configs/train/default.yaml`) and `load_train_config`, which reads a YAML file (a
`base:` file under it) and checks the env config too, so a bad config fails before training.
"""

from __future__ import annotations

import math
import os
import warnings
from typing import Any, Literal

import numpy as np
from pydantic import Field, field_validator, model_validator

from agents.policies.loading import Algo
from softarm_env.config import ConfigError, EnvConfig, Settings, load_config, merge, read_yaml, validate

from .lagrangian import LagrangianParams
from .warm_start import WarmStartParams, check_off_policy_warm_start

OFF_POLICY = ("sac", "tqc")  # with a replay buffer (checkpointed beside the model)


class PPOParams(Settings):
    # the defaults are configs/train/additive_residual.yaml's: small, KL-limited updates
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
    # the entropy coefficient: "auto" (learned, starting at 1), "auto_<start>", or a fixed value
    ent_coef: str | float = "auto"
    buffer_size: int = Field(200_000, ge=1000)
    batch_size: int = Field(256, ge=8)
    learning_starts: int = Field(2000, ge=0)
    # an update of gradient_steps every train_freq steps of the VecEnv (decisions with one env;
    # SB3's defaults 1 and 1); at 100 Hz a train_freq of 5 gives the 20 Hz variants' number of
    # updates per control step
    train_freq: int = Field(1, ge=1)
    gradient_steps: int = Field(1, ge=1)
    gamma: float = Field(0.99, gt=0.0, le=1.0)
    # the actor's starting action noise. None: SB3's own start (its log-std is a linear layer
    # of the features, std about 1 at first); a value: that layer starts as this constant
    # (weights 0), e.g. -3 (std 0.05 before the tanh) to fine-tune a clone near it
    initial_log_std: float | None = Field(None, ge=-10.0, le=2.0)
    net_arch: tuple[int, ...] = (64, 64)

    @model_validator(mode="before")
    @classmethod
    def _old_log_std_init(cls, data: Any) -> Any:
        """Run configs written before initial_log_std hold sac/tqc.log_std_init. Before commit
        ebe14a0 it was SB3's own setting, which acts only with gSDE, so those runs ran SB3's
        start: it is dropped, so that such a config still reproduces its run (a warning names
        a value; null is dropped silently). From ebe14a0 to 63839f1 it acted: such a config
        needs its value as initial_log_std, which the warning says."""
        if isinstance(data, dict) and "log_std_init" in data:
            value = data["log_std_init"]
            data = {k: v for k, v in data.items() if k != "log_std_init"}
            if value is not None:
                warnings.warn(
                    f"sac/tqc.log_std_init {value!r} is ignored: before commit ebe14a0 it never acted (SB3 uses it "
                    "only with gSDE); a run config written from ebe14a0 to 63839f1, where it set the actor's "
                    f"starting noise, needs initial_log_std {value!r} instead",
                    UserWarning,
                    stacklevel=1,
                )
        return data

    @field_validator("ent_coef", mode="before")
    @classmethod
    def _ent_coef(cls, value: Any) -> str | float:
        """SB3's forms: "auto", "auto_<start>" (split at the one "_"), or a number >= 0 (a
        string YAML leaves unparsed, such as "1e-3", is read as one)."""
        bad = f"ent_coef {value!r} must be 'auto', 'auto_<start > 0>' or a number >= 0"
        if isinstance(value, str) and value.startswith("auto"):
            parts = value.split("_")
            if value == "auto":
                return value
            try:
                ok = len(parts) == 2 and parts[0] == "auto" and 0 < float(parts[1]) < math.inf
            except ValueError:
                ok = False
            if not ok:
                raise ValueError(bad)
            return value
        try:
            number = float(value)
        except (TypeError, ValueError):
            raise ValueError(bad) from None
        if isinstance(value, bool) or not 0 <= number < math.inf:
            raise ValueError(bad)
        return number


class TQCParams(SACParams):
    # TQC (sb3-contrib): SAC with distributional critics, the top quantiles of each dropped
    n_quantiles: int = Field(25, ge=1, le=1000)
    top_quantiles_to_drop_per_net: int = Field(2, ge=0, le=1000)
    n_critics: int = Field(2, ge=1, le=10)


class TrainConfig(Settings):
    """One training run (`configs/train/default.yaml`). "recurrent_ppo" (sb3-contrib's
    RecurrentPPO, an LSTM policy) takes the `ppo` section, "tqc" the `tqc` section."""

    algo: Algo = "ppo"
    # SB3's timesteps are the env's steps: decisions, each controller.decision_steps control steps
    total_timesteps: int = Field(150_000, ge=1)
    seed: int = Field(0, ge=0)
    n_envs: int = Field(2, ge=1, le=64)
    vec_env: Literal["subproc", "dummy"] = "subproc"
    # the learner's torch threads; None: with SubprocVecEnv workers the cores they leave free
    # (at least 1: agents/policies/cores.py), else torch's own choice
    torch_threads: int | None = Field(None, ge=1, le=256)
    # env config: a registered variant (softarm_env.variants), a YAML path ("" = defaults)
    # under the variant's preset, and overrides on top (scenario distribution, reward, ...)
    env_id: str = "SoftArmHRC-v0"
    env_config: str = ""
    env: dict[str, Any] = {}
    # > 0: the discount as a horizon in seconds, gamma = exp(-decision_dt_s / horizon_s), so a
    # change of the decision rate keeps the horizon (replaces ppo.gamma / sac.gamma); 0: those
    horizon_s: float = Field(0.0, ge=0.0, le=1e4)
    # model selection on the suite's validation split (agents/evaluation/episodes.py `cases`; never the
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
    tqc: TQCParams = TQCParams()
    # clone a teacher policy before the first update (agents/training/warm_start.py): PPO's
    # mean and value; SAC/TQC's replay buffer, actor and critic. The clone is checked on the
    # validation split at step 0
    warm_start: WarmStartParams = WarmStartParams()
    # the impulse as a constraint (dual ascent on a multiplier; agents/training/lagrangian.py)
    lagrangian: LagrangianParams = LagrangianParams()
    progress_bar: bool = True

    @model_validator(mode="after")
    def _some_eval_episodes(self) -> TrainConfig:
        if self.eval_episodes + self.eval_per_named == 0:
            raise ValueError("eval_episodes and eval_per_named are both 0: model selection would have no episodes")
        if self.lagrangian.impulse_limit_ns > 0 and self.algo not in ("ppo", "recurrent_ppo"):
            raise ValueError(
                f"lagrangian.impulse_limit_ns {self.lagrangian.impulse_limit_ns} takes a dual step per rollout and needs "
                f"an on-policy algo ('ppo', 'recurrent_ppo'), not {self.algo!r}"
            )
        if self.warm_start.teacher and self.algo == "recurrent_ppo":
            raise ValueError(
                f"warm_start.teacher {self.warm_start.teacher!r} needs algo 'ppo', 'sac' or 'tqc', not {self.algo!r}"
            )
        if self.warm_start.model and (self.warm_start.teacher or self.algo != "ppo"):
            raise ValueError(
                f"warm_start.model {self.warm_start.model!r} starts a PPO run from a saved PPO model: it needs algo "
                f"'ppo' (not {self.algo!r}) and no warm_start.teacher (not {self.warm_start.teacher!r})"
            )
        if self.warm_start.teacher and self.algo in OFF_POLICY:
            check_off_policy_warm_start(self.algo, self.algo_params().learning_starts, self.warm_start.dagger_rounds)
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
        return self.algo_params().gamma

    def algo_params(self) -> PPOParams | SACParams:
        """The section of the chosen algorithm (recurrent_ppo reads ppo's)."""
        return {"ppo": self.ppo, "recurrent_ppo": self.ppo, "sac": self.sac, "tqc": self.tqc}[self.algo]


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
                "validation split (agents/evaluation/episodes.py SPLIT_SEEDS); remove the key"
            )
        data = {k: v for k, v in data.items() if k != "eval_seed"}
    where = f"training config {os.fspath(path)!r}" if path else "training config"
    cfg = validate(TrainConfig, merge(data, overrides or {}), where)
    cfg.env_config_model()
    return cfg
