"""Hand-written controllers wrapped as policies with SB3's predict() protocol.

A policy reads the observation (named slots) and the env's C-obstacle near q (the same
perception output the env's own baseline uses, `env.unwrapped.obstacle_cells_near()`),
and returns the action that makes the env apply its command: the command itself in
"absolute" mode, the (clipped) difference to the env's base command over beta in
"residual" mode. They run through `stable_baselines3.common.evaluation.evaluate_policy`
(single env, or a DummyVecEnv of one) like a learned policy.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import gymnasium as gym
import numpy as np

from softarm_env.config import CForceConfig, StiffnessConfig
from softarm_env.control import baseline_from_config, preset

CFORCE_VARIANTS = ("none", "static", "md", "pd", "cog")
STIFFNESS_PRESETS = ("max", "min", "v_vst", "cf_vsta", "cf_vstb", "combined")


class BaselinePolicy:
    """Arimoto + C-force `cforce` + stiffness law `stiffness` (a preset name or a config).

    Defaults: the env's own configured baseline (so its residual action is zero).
    """

    def __init__(self, env: gym.Env, cforce: str | CForceConfig | None = None,
                 stiffness: str | StiffnessConfig | None = None) -> None:
        base = env.unwrapped
        cfg = base.config
        self._env = base
        self.slices = base.obs_slices
        if cforce is None:
            cforce_cfg = cfg.controller.cforce
        elif isinstance(cforce, str):
            if cforce not in CFORCE_VARIANTS:
                raise ValueError(f"cforce {cforce!r} is not one of {CFORCE_VARIANTS}")
            cforce_cfg = dataclasses.replace(cfg.controller.cforce, variant=cforce)
        else:
            cforce_cfg = cforce
        if stiffness is None:
            stiffness_cfg = cfg.controller.stiffness
        elif isinstance(stiffness, str):
            stiffness_cfg = dataclasses.replace(preset(stiffness), k1_rad_per_s=cfg.controller.stiffness.k1_rad_per_s,
                                                k2_nm=cfg.controller.stiffness.k2_nm,
                                                nu_rad_per_s_per_nm=cfg.controller.stiffness.nu_rad_per_s_per_nm)
        else:
            stiffness_cfg = stiffness
        self.name = f"{cforce_cfg.variant}+{stiffness if isinstance(stiffness, str) else stiffness_cfg.policy}"
        self.controller = baseline_from_config(cfg, base.kinematics.gravity_torque, base.dt,
                                               base.cell_volume_rad3, cforce_cfg, stiffness_cfg)

    def reset(self) -> None:
        self.controller.reset()

    def action(self, obs: np.ndarray) -> np.ndarray:
        """The action for the env's present step. The joint state and target are read from
        the env in float64 (the float32 observation rounds them), so that the env's own
        baseline and this policy compute bit-identical commands."""
        env = self._env
        if env.elapsed_steps == 0:
            self.controller.reset()
        q, qdot = env.joint_state
        cmd = self.controller.command(q, qdot, env.task.target_rad, env.obstacle_cells_near())
        own = env.encode_action(cmd.torque_nm, cmd.stiffness_fraction)
        if env.residual:
            if env.residual_scale == 0:
                return np.zeros(6)
            return np.clip((own - env.base_action) / env.residual_scale, -1.0, 1.0)
        return own

    def predict(self, observation: Any, state: Any = None, episode_start: Any = None,
                deterministic: bool = True) -> tuple[np.ndarray, Any]:
        if isinstance(observation, dict):
            batched = np.asarray(observation["state"]).ndim == 2
        else:
            batched = np.asarray(observation).ndim == 2
        if not batched:
            return self.action(observation), state
        obs = observation["state"] if isinstance(observation, dict) else observation
        if len(obs) != 1:
            raise ValueError("a BaselinePolicy drives one env; got a batch of "
                             f"{len(obs)} observations")
        return self.action(obs[0])[None], state


class ArimotoPolicy(BaselinePolicy):
    """Arimoto PD + gravity compensation alone, at full stiffness (no C-force)."""

    def __init__(self, env: gym.Env) -> None:
        super().__init__(env, cforce="none", stiffness="max")
