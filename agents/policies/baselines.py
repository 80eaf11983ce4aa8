"""The baseline controllers as policies with SB3's predict() protocol.

The env computes its configured baseline (Arimoto + C-force + stiffness law) at every
step and puts its command in the observation (`base_action` slot). A `BaselinePolicy`
replays it: the zero action in "residual" mode (exactly the baseline, whatever the action
interface), the observed command in "absolute" mode (rounded to float32 by the observation).
With an absolute joint interface there is no baseline under the action; the policy is then
the PD toward the task's target at the stiffness law's stiffness, without the C-force
("joint_position": the target itself; "joint_delta": the increment that takes the tracked
target toward it, at most joint_delta_max_rad per decision). It reads only the
observation, so it drives any VecEnv (Dummy or Subproc, any number of envs) through
`stable_baselines3.common.evaluation.evaluate_policy`.

To run another combination, configure the env's baseline: `baseline_overrides(cforce,
stiffness)` gives the config overrides, e.g.
`gym.make("SoftArmHRC-v0", overrides=baseline_overrides("pd", "cf_vstb"))`.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np

from softarm_env.action import action_size, joint_position_action
from softarm_env.config import EnvConfig, load_config
from softarm_env.control.stiffness import preset_fields
from softarm_env.names import CFORCE_VARIANTS, N_ACTIONS, STIFFNESS_PRESETS
from softarm_env.observation import obs_slices, slots_for


def baseline_overrides(cforce: str | None = None, stiffness: str | None = None) -> dict:
    """Config overrides that make the env's baseline use C-force variant `cforce` and the
    stiffness preset `stiffness` (None keeps the configured one)."""
    controller: dict = {}
    if cforce is not None:
        if cforce not in CFORCE_VARIANTS:
            raise ValueError(f"cforce {cforce!r} is not one of {list(CFORCE_VARIANTS)}")
        controller["cforce"] = {"variant": cforce}
    if stiffness is not None:
        if stiffness not in STIFFNESS_PRESETS:
            raise ValueError(f"stiffness {stiffness!r} is not one of {list(STIFFNESS_PRESETS)}")
        controller["stiffness"] = preset_fields(stiffness)
    return {"controller": controller} if controller else {}


def _config_of(env: Any) -> EnvConfig:
    """The EnvConfig of a gym.Env, a VecEnv (its first env's; all must agree), or a config."""
    if isinstance(env, EnvConfig):
        return env
    if isinstance(env, gym.Env):
        return env.unwrapped.config
    if hasattr(env, "get_attr"):  # an SB3 VecEnv
        configs = env.get_attr("config")
        if any(c != configs[0] for c in configs[1:]):
            raise ValueError("the envs of this VecEnv have different configs; give a policy per config")
        return configs[0]
    return load_config(env)


class BaselinePolicy:
    """The env's configured baseline as a policy (see module docstring).

    `env`: the env (gym.Env, SB3 VecEnv) or its EnvConfig, to read the action mode and the
    observation layout from.
    """

    def __init__(self, env: Any) -> None:
        cfg = _config_of(env)
        self.action_mode = cfg.controller.action_mode
        self.interface = cfg.controller.action_interface
        self.n_actions = action_size(cfg)  # the reflex entry, if any, the baseline leaves at 0
        slots = obs_slices(slots_for(cfg))  # this config's layout: its optional slots included
        self.base_slice, self.q_slice, self.target_slice = (
            slots["base_action"],
            slots["joint_angle_rad"],
            slots["target_angle_rad"],
        )
        self.joint_target_slice = slots.get("joint_target_rad")
        joints = cfg.arm.joints
        self.lower_rad = np.array([j.lower_limit_rad for j in joints])
        self.upper_rad = np.array([j.upper_limit_rad for j in joints])
        self.delta_max_rad = cfg.controller.joint_delta_max_rad
        c = cfg.controller
        self.name = f"{c.cforce.variant}+{c.stiffness.policy}[{c.stiffness.min_fraction:g}-{c.stiffness.max_fraction:g}]"

    def action(self, observation: Any) -> np.ndarray:
        """The action(s) (..., the env's entries) for observation(s) (..., D) or a Dict observation."""
        state = np.asarray(observation["state"] if isinstance(observation, dict) else observation)
        if self.action_mode == "residual":
            return np.zeros(state.shape[:-1] + (self.n_actions,), dtype=np.float32)
        if self.interface == "joint_position":
            target = state[..., self.target_slice]
            action = joint_position_action(target, self.lower_rad, self.upper_rad)
        elif self.interface == "joint_delta":  # toward the task's target from the tracked one
            error = state[..., self.target_slice] - state[..., self.joint_target_slice]
            action = np.clip(error / self.delta_max_rad, -1.0, 1.0)
        else:
            return state[..., self.base_slice].astype(np.float32)
        if self.n_actions > action.shape[-1]:  # the reflex entry, off
            action = np.concatenate([action, np.zeros(action.shape[:-1] + (1,))], axis=-1)
        return action.astype(np.float32)

    def predict(
        self, observation: Any, state: Any = None, episode_start: Any = None, deterministic: bool = True
    ) -> tuple[np.ndarray, Any]:
        return self.action(observation), state


# the env settings an EscapePolicy needs: progress slots to read, the C-force gain to act on
ESCAPE_OVERRIDES = {"observation": {"progress_memory": True}, "controller": {"residual_torque": "cforce_gain"}}


def escape_clearances(clear_m: float = 0.0, near_rad: float = 0.0, near_clear_m: float | None = None) -> dict[str, float]:
    """The clearances (m) an EscapePolicy with these arguments reads, by name: clear_m, and
    near_clear_m (default clear_m) only with near_rad > 0; those > 0 only."""
    near_clear_m = clear_m if near_clear_m is None else near_clear_m
    clearances = {"clear_m": clear_m} | ({"near_clear_m": near_clear_m} if near_rad > 0 else {})
    return {k: v for k, v in clearances.items() if v > 0}


def escape_overrides(clear_m: float = 0.0, near_rad: float = 0.0, near_clear_m: float | None = None) -> dict:
    """The env settings EscapePolicy(clear_m=..., near_rad=..., near_clear_m=...) runs in:
    ESCAPE_OVERRIDES, and with a clearance in use the seen-person distance slot it reads."""
    if escape_clearances(clear_m, near_rad, near_clear_m):
        return {**ESCAPE_OVERRIDES, "observation": {**ESCAPE_OVERRIDES["observation"], "seen_person_distance": True}}
    return ESCAPE_OVERRIDES


class EscapePolicy(BaselinePolicy):
    """A hand-written rule in the C-force-gain residual's action space, to measure what that
    space can buy: the baseline, except that after `after_s` s without progress towards
    the target the C-force's gain drops to `gain` on every joint, until progress resumes
    (the distance falls 0.02 rad below its best so far: softarm_env.progress). With
    `clear_m` > 0 it lets go only while the arm is more than clear_m from every person the
    cameras see (`seen_person_distance_m`, not counting unseen space): it escapes from the
    grey area and the shadows, not from a seen person (an estimate from the frames in use,
    not a safety bound: docs/training.md, "What the policy sees"). With `near_rad` > 0 it
    also lets go while the arm is within near_rad (joint-space distance, rad) of the target,
    under the clearance `near_clear_m` (default: clear_m), so a target in the grey area is reached rather than
    escaped towards and pushed back from in turns. In an env with the reflex
    entry (controller.residual_reflex_gain > 0) it always sets it to 1: it yields to any
    contact at the configured gain. Needs an env with ESCAPE_OVERRIDES
    (residual mode), and with a clearance in use `observation.seen_person_distance`
    (escape_overrides with the same arguments gives both)."""

    def __init__(
        self,
        env: Any,
        after_s: float = 0.5,
        gain: float = 0.0,
        clear_m: float = 0.0,
        near_rad: float = 0.0,
        near_clear_m: float | None = None,
    ) -> None:
        cfg = _config_of(env)
        super().__init__(cfg)
        c = cfg.controller
        if c.action_mode != "residual" or c.residual_torque != "cforce_gain":
            raise ValueError(
                "EscapePolicy needs controller.action_mode 'residual' and residual_torque 'cforce_gain', "
                f"not {c.action_mode!r} and {c.residual_torque!r} (ESCAPE_OVERRIDES sets them)"
            )
        if not cfg.observation.progress_memory:
            raise ValueError("EscapePolicy needs observation.progress_memory: true (ESCAPE_OVERRIDES sets it)")
        used = escape_clearances(clear_m, near_rad, near_clear_m)
        near_clear_m = clear_m if near_clear_m is None else near_clear_m
        if used and not cfg.observation.seen_person_distance:
            raise ValueError(
                f"EscapePolicy with {', '.join(f'{k} {v}' for k, v in used.items())} > 0 needs "
                "observation.seen_person_distance: true (escape_overrides with the same arguments sets it)"
            )
        if (
            not after_s >= 0  # inf: never escapes (the baseline, with the reflex if the env has it)
            or not 0.0 <= gain <= 2.0
            or not (np.isfinite(clear_m) and clear_m >= 0)
            or not (np.isfinite(near_rad) and near_rad >= 0)
            or not (np.isfinite(near_clear_m) and near_clear_m >= 0)
        ):
            raise ValueError(
                "EscapePolicy needs after_s >= 0, gain in [0, 2], clear_m, near_rad and near_clear_m >= 0; "
                f"got {after_s}, {gain}, {clear_m}, {near_rad}, {near_clear_m}"
            )
        clip_m = cfg.observation.seen_person_distance_max_m
        if used and 0 < clip_m <= max(used.values()):
            raise ValueError(
                f"EscapePolicy with {', '.join(f'{k} {v}' for k, v in used.items())} needs "
                f"observation.seen_person_distance_max_m above it, not {clip_m}"
            )
        slots = obs_slices(slots_for(cfg))
        self.since = slots["time_since_progress_s"]
        self.to_target = slots["distance_to_target_rad"]
        self.clearance = slots.get("seen_person_distance_m")
        self.after_s, self.gain, self.clear_m = float(after_s), float(gain), float(clear_m)
        self.near_rad, self.near_clear_m = float(near_rad), float(near_clear_m)

    def action(self, observation: Any) -> np.ndarray:
        state = np.asarray(observation["state"] if isinstance(observation, dict) else observation)
        stuck = state[..., self.since] > self.after_s  # (..., 1)
        if self.clear_m > 0:
            stuck &= state[..., self.clearance] > self.clear_m
        if self.near_rad > 0:
            near = state[..., self.to_target] < self.near_rad
            if self.near_clear_m > 0:
                near &= state[..., self.clearance] > self.near_clear_m
            stuck |= near
        a = np.zeros(state.shape[:-1] + (self.n_actions,), dtype=np.float32)
        a[..., :3] = np.where(stuck, 1.0 - self.gain, 0.0)
        a[..., N_ACTIONS:] = 1.0  # the env's contact reflex at full gain, if it has that entry
        return a


def arimoto_overrides() -> dict:
    """The Arimoto PD + gravity compensation alone, at full stiffness (no C-force)."""
    return baseline_overrides(cforce="none", stiffness="max")
