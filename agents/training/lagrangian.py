"""The impulse as a constraint: a Lagrange multiplier on the episode's impulse, raised by dual
ascent while the training episodes' mean impulse exceeds a limit and lowered (to 0) while it
is below, instead of a fixed reward weight.

    reward_t = env reward_t - lambda * impulse_t          (impulse_t in N s, per decision)
    lambda <- max(0, lambda + lr * (mean episode impulse - limit))   after every rollout

The price sits under VecNormalize (the policy learns from the priced reward) and on top of the
env's own impulse weight (reward.impulse_weight_per_ns). The multiplier is written to
`<run>/lagrangian.json` after every update (atomically), and a resumed run starts from it.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
from pydantic import Field
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.vec_env import VecEnvWrapper

from softarm_env.config import Settings
from softarm_env.files import save_atomically


class LagrangianParams(Settings):
    # > 0: the limit (N s) on the training episodes' mean impulse; 0: no constraint
    impulse_limit_ns: float = Field(0.0, ge=0.0, le=1e4)
    lr_per_ns: float = Field(20.0, gt=0.0, le=1e6)  # multiplier change per N s of excess, per rollout
    initial: float = Field(0.0, ge=0.0, le=1e6)  # the multiplier's start (reward per N s)


class ImpulsePrice(VecEnvWrapper):
    """Subtracts multiplier * info["impulse_ns"] from each env's reward; keeps the impulse of
    the episodes that end, for the dual step."""

    def __init__(self, venv, multiplier: float) -> None:
        super().__init__(venv)
        self.multiplier = float(multiplier)
        self._running = np.zeros(venv.num_envs)
        self.finished: list[float] = []

    def reset(self):
        self._running[:] = 0.0
        return self.venv.reset()

    def step_wait(self):
        obs, rewards, dones, infos = self.venv.step_wait()
        impulse = np.array([info["impulse_ns"] for info in infos])
        self._running += impulse
        for i in np.flatnonzero(dones):
            self.finished.append(float(self._running[i]))
            self._running[i] = 0.0
        return obs, rewards - self.multiplier * impulse, dones, infos


def find_price(vec) -> ImpulsePrice:
    """The ImpulsePrice inside a VecEnv stack."""
    while not isinstance(vec, ImpulsePrice):
        if not hasattr(vec, "venv"):
            raise ValueError("the training VecEnv has no ImpulsePrice (lagrangian.impulse_limit_ns is 0)")
        vec = vec.venv
    return vec


class DualAscent(BaseCallback):
    """After every rollout: the dual step on the multiplier from the episodes that ended."""

    def __init__(self, params: LagrangianParams, state_path: Path) -> None:
        super().__init__()
        self.params, self.state_path = params, Path(state_path)

    def _on_step(self) -> bool:
        return True

    def _on_rollout_end(self) -> None:
        price = find_price(self.model.get_env())
        if price.finished:
            excess = float(np.mean(price.finished)) - self.params.impulse_limit_ns
            price.multiplier = max(0.0, price.multiplier + self.params.lr_per_ns * excess)
            self.logger.record("lagrangian/mean_episode_impulse_ns", float(np.mean(price.finished)))
            price.finished = []
        self.logger.record("lagrangian/multiplier", price.multiplier)
        state = {"multiplier": price.multiplier, "timesteps": self.num_timesteps}
        save_atomically(lambda tmp: Path(tmp).write_text(json.dumps(state)), self.state_path)


def starting_multiplier(params: LagrangianParams, state_path: Path) -> float:
    """A resumed run's last multiplier, else the configured start."""
    path = Path(state_path)
    return float(json.loads(path.read_text())["multiplier"]) if path.is_file() else params.initial
