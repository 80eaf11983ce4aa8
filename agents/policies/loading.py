"""The one policy loader: `load_policy(spec, env_cfg)` turns any policy spec the commands
accept into (policy, env config to run it in), every policy with SB3's predict().

Specs: `baseline` / `zero` (the env's configured baseline: the zero residual),
`baseline:<cforce>:<stiffness preset>`, `privileged` (the baseline fed the people's geometric
C-obstacle: `perception.source: ground_truth`), `escape[:<after s>[:<gain>[:<clear m>[:<near
rad>[:<near clear m>]]]]]` (agents.policies.baselines `EscapePolicy`), `random`, or an SB3 model
file `.zip` (PPO or SAC, with its VecNormalize statistics `<stem>_vecnormalize.pkl` when they
exist: `load_model`), checked against the env's action and observation spaces.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Literal, get_args

import numpy as np

from softarm_env.action import action_size
from softarm_env.config import EnvConfig, load_config
from softarm_env.observation import observation_spec

from .baselines import BaselinePolicy, EscapePolicy, baseline_overrides, escape_overrides

__all__ = ["NormalizedPolicy", "RandomPolicy", "check_model_fits", "load_model", "load_policy", "stats_path"]


class RandomPolicy:
    """Uniform random actions in [-1, 1]^n (seeded; n the env's action entries)."""

    def __init__(self, seed: int = 0, n_actions: int = 6) -> None:
        self.rng, self.n_actions = np.random.default_rng(seed), n_actions

    def predict(self, obs, state=None, episode_start=None, deterministic=True):
        return self.rng.uniform(-1, 1, size=self.n_actions).astype(np.float32), state


def load_policy(spec: str, env_cfg: EnvConfig):
    """(policy, env config to run it in) for a policy spec (see module docstring)."""
    if spec in ("baseline", "zero"):
        return BaselinePolicy(env_cfg), env_cfg
    if spec == "privileged":
        cfg = load_config(env_cfg, {"perception": {"source": "ground_truth"}})
        return BaselinePolicy(cfg), cfg
    if spec.startswith("baseline:"):
        parts = spec.split(":")
        if len(parts) != 3:
            raise SystemExit(f"--policy {spec!r}: write baseline:<cforce>:<stiffness preset>")
        try:
            cfg = load_config(env_cfg, baseline_overrides(parts[1], parts[2]))
        except ValueError as exc:
            raise SystemExit(f"--policy {spec!r}: {exc}") from None
        return BaselinePolicy(cfg), cfg
    if spec == "escape" or spec.startswith("escape:"):
        parts = spec.split(":")[1:]
        try:
            values = [float(x) for x in parts]
            cfg = load_config(env_cfg, escape_overrides(*values[2:]))
            return EscapePolicy(cfg, *values), cfg
        except (TypeError, ValueError) as exc:
            raise SystemExit(
                f"--policy {spec!r}: write escape[:<after s>[:<gain>[:<clear m>[:<near rad>[:<near clear m>]]]]] ({exc})"
            ) from None
    if spec == "random":
        return RandomPolicy(n_actions=action_size(env_cfg)), env_cfg
    path = Path(spec)
    if path.suffix != ".zip" or not path.is_file():
        raise SystemExit(
            f"--policy {spec!r}: not baseline[:cforce:stiffness], privileged, zero, escape[:s[:gain[:clear m[:near rad[:near clear m]]]]], random or an existing .zip"
        )
    try:
        policy = load_model(path)
    except ValueError as exc:
        raise SystemExit(f"--policy {spec!r}: {exc}") from None
    check_model_fits(spec, getattr(policy, "model", policy), env_cfg)
    return policy, env_cfg


def check_model_fits(spec: str, model, env_cfg: EnvConfig) -> None:
    """SystemExit unless the SB3 model's action and state-observation spaces are the env's
    (the reflex entry, the observation slots and their bounds), before any episode runs."""
    actions = (action_size(env_cfg),)
    if tuple(model.action_space.shape) != actions:
        raise SystemExit(
            f"--policy {spec!r}: its action has shape {tuple(model.action_space.shape)}, the env's {actions} "
            "(controller.residual_reflex_gain > 0 adds the reflex entry, last); give the model's own env with --env-config"
        )
    if env_cfg.observation.include_depth_image:
        return
    obs_spec = observation_spec(env_cfg)
    state, theirs = obs_spec.space, model.observation_space
    same = np.ones(state.shape, bool)
    if "time_since_progress_s" in obs_spec.slices:  # bounded by the time limit, which an evaluation may lengthen
        same[obs_spec.slices["time_since_progress_s"]] = False
    fits = theirs.shape == state.shape and all(
        np.allclose(np.asarray(x)[same], np.asarray(y)[same]) for x, y in ((theirs.low, state.low), (theirs.high, state.high))
    )
    if not fits:
        raise SystemExit(
            f"--policy {spec!r}: its observation space {theirs} is not the env's {state} (the observation slots, "
            "or their bounds such as observation.seen_person_distance_max_m); give the model's own env with --env-config"
        )


def stats_path(model_path: str | os.PathLike) -> Path:
    """Where the observation-normalisation statistics of a model file live."""
    p = Path(model_path)
    return p.with_name(p.stem + "_vecnormalize.pkl")


class NormalizedPolicy:
    """An SB3 model fed observations normalised with saved VecNormalize statistics."""

    def __init__(self, model, stats) -> None:
        self.model, self.stats = model, stats

    def predict(self, obs, state=None, episode_start=None, deterministic=True):
        return self.model.predict(self.stats.normalize_obs(obs), state, episode_start, deterministic)


Algo = Literal["ppo", "sac", "tqc", "recurrent_ppo"]  # the algorithms a model file may be of
ALGORITHM_NAMES: tuple[str, ...] = get_args(Algo)


def algorithm_class(name: str):
    """The SB3 (or sb3-contrib) class of an algorithm name."""
    if name not in ALGORITHM_NAMES:
        raise ValueError(f"algorithm {name!r} is not one of {list(ALGORITHM_NAMES)}")
    if name in ("ppo", "sac"):
        import stable_baselines3

        return getattr(stable_baselines3, name.upper())
    import sb3_contrib

    return sb3_contrib.TQC if name == "tqc" else sb3_contrib.RecurrentPPO


def check_model_file(path: str | os.PathLike) -> None:
    """ValueError naming `path` unless it is a whole SB3 model file (a zip with its data and
    policy parameters whose entries read back): a run killed while writing leaves a cut one."""
    import zipfile

    p = Path(path)
    if not p.is_file():
        raise ValueError(f"{p}: no such model file")
    try:
        with zipfile.ZipFile(p) as z:
            names = set(z.namelist())
            bad = z.testzip()
    except (zipfile.BadZipFile, OSError, EOFError) as exc:
        raise ValueError(f"{p} is damaged, not a whole model file ({exc}); use an earlier checkpoint") from None
    if bad is not None or not {"data", "policy.pth"} <= names:
        what = f"entry {bad!r} does not read back" if bad is not None else f"entries {sorted(names)} lack data/policy.pth"
        raise ValueError(f"{p} is damaged, not a whole model file ({what}); use an earlier checkpoint")


def saved_algorithm(path: str | os.PathLike) -> str:
    """The algorithm name of a model file, from the module of its saved policy class."""
    import json
    import zipfile

    with zipfile.ZipFile(path) as z:
        module = json.loads(z.read("data")).get("policy_class", {}).get("__module__", "")
    for key, name in (("recurrent", "recurrent_ppo"), ("tqc", "tqc"), ("sac", "sac"), ("stable_baselines3.common", "ppo")):
        if key in module:
            return name
    raise ValueError(f"{path}: its policy class comes from {module!r}, not PPO, SAC, TQC or RecurrentPPO")


def load_model(path: str | os.PathLike):
    """A PPO, SAC, TQC or RecurrentPPO model file as a policy with predict(), with its
    VecNormalize statistics (<stem>_vecnormalize.pkl) when they exist; ValueError naming a
    damaged file."""
    import pickle

    check_model_file(path)
    try:
        model = algorithm_class(saved_algorithm(path)).load(path, device="cpu")
    except (KeyError, ValueError, TypeError, AttributeError) as exc:
        raise ValueError(f"{path} is not a PPO, SAC, TQC or RecurrentPPO model file ({exc})") from None
    stats = stats_path(path)
    if stats.is_file():
        with stats.open("rb") as fh:
            vecnorm = pickle.load(fh)
        vecnorm.training = False
        return NormalizedPolicy(model, vecnorm)
    return model
