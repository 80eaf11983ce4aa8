"""Hand-written controllers wrapped as policies with SB3's predict() protocol.

They read only the observation (named slots) and the env's model parameters, so they run
through `stable_baselines3.common.evaluation.evaluate_policy` like a learned policy.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np

from softarm_env.control import ArimotoController


class ArimotoPolicy:
    """Arimoto PD + gravity compensation at a constant stiffness fraction (absolute actions)."""

    def __init__(self, env: gym.Env, stiffness_fraction: float = 1.0) -> None:
        base = env.unwrapped
        cfg = base.config
        self._env = base
        self.slices = base.obs_slices
        self.stiffness_fraction = np.full(3, float(stiffness_fraction))
        self.controller = ArimotoController(
            cfg.arimoto.kp_nm_per_rad, cfg.arimoto.kd_nms_per_rad,
            base.kinematics.gravity_torque if cfg.arimoto.gravity_compensation else None)

    def action(self, obs: np.ndarray) -> np.ndarray:
        q = obs[self.slices["joint_angle_rad"]].astype(float)
        qdot = obs[self.slices["joint_speed_rad_per_s"]].astype(float)
        target = obs[self.slices["target_angle_rad"]].astype(float)
        tau = self.controller.torque(q, qdot, target)
        return self._env.encode_action(tau, self.stiffness_fraction)

    def predict(self, observation: np.ndarray, state: Any = None, episode_start: Any = None,
                deterministic: bool = True) -> tuple[np.ndarray, Any]:
        obs = np.asarray(observation)
        if obs.ndim == 1:
            return self.action(obs), state
        return np.stack([self.action(o) for o in obs]), state
