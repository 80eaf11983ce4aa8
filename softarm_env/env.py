"""SoftArmHRCEnv: the SoftArm with variable-stiffness joints as a Gymnasium environment.

One control step (control_dt_s) = decode action -> allocate pressures -> `substeps`
physics steps (pressure lag, VSA torque re-applied every step, contact impulse summed)
-> observe -> reward terms.
"""

from __future__ import annotations

import math
from typing import Any

import gymnasium as gym
import numpy as np
import pybullet as pb
from gymnasium import spaces

from .arm import SoftArm
from .config import ConfigSource, EnvConfig, load_config
from .control import Command, baseline_from_config
from .impact import ImpactMonitor
from .kinematics import ArmKinematics
from .motions import load_scenario
from .people import People
from .perceive import Percept, Perception
from .sim import PhysicsClient
from .task import PointToPointTask
from .vsa import VSABank

# Observation slots, in order: name -> width. README documents each one.
OBS_LAYOUT: tuple[tuple[str, int], ...] = (
    ("joint_angle_rad", 3),
    ("joint_speed_rad_per_s", 3),
    ("stiffness_fraction", 3),
    ("target_angle_rad", 3),
    ("d_min_m", 1),
    ("cartesian_distance_m", 1),
    ("cforce_nm", 3),
    ("base_action", 6),
)
CFORCE_OBS_LIMIT_NM = 100.0  # the C-force slot is clipped to +-this


def obs_slices(layout: tuple[tuple[str, int], ...] = OBS_LAYOUT) -> dict[str, slice]:
    """name -> slice of the flat observation."""
    out, start = {}, 0
    for name, width in layout:
        out[name] = slice(start, start + width)
        start += width
    return out


class SoftArmHRCEnv(gym.Env):
    """Point-to-point motion of the 3-DOF SoftArm with antagonistic VSA joints among people.

    Action (Box [-1, 1]^6): per joint a torque command u_tau and a stiffness command u_s,
    in "normalised command" units: tau = u_tau * max_torque_nm; stiffness fraction =
    s_min + (u_s + 1)/2 (1 - s_min). In "residual" mode (default) the command is
    clip(base + beta * action) with base the baseline controller's command; in "absolute"
    mode it is the action. Finite out-of-range actions are clipped to [-1, 1]; NaN/inf or
    a wrong shape raise ValueError.
    """

    metadata = {"render_modes": ["rgb_array", "human"], "render_fps": 100}

    def __init__(self, config: ConfigSource = None, render_mode: str | None = None,
                 overrides: dict | None = None) -> None:
        super().__init__()
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode={render_mode!r} is not one of "
                             f"{self.metadata['render_modes']}")
        self.config: EnvConfig = load_config(config, overrides)
        cfg = self.config
        self.render_mode = render_mode
        self.metadata = {**type(self).metadata, "render_fps": round(1.0 / cfg.sim.control_dt_s)}
        self.dt = cfg.sim.control_dt_s
        self.substeps = cfg.sim.substeps
        self.max_episode_steps = cfg.max_episode_steps

        self.kinematics = ArmKinematics(cfg.arm, cfg.sim.gravity_m_per_s2)
        self.vsa = VSABank(cfg.arm.joints)
        self._lag = self.vsa.lag_factor(cfg.sim.physics_dt_s)
        self.task = PointToPointTask(cfg.task, cfg.reward, self.kinematics, self._holdable)

        self.sim = PhysicsClient(cfg.sim.physics_dt_s, cfg.sim.gravity_m_per_s2,
                                 cfg.sim.solver_iterations, gui=(render_mode == "human"))
        self.arm = SoftArm(self.sim, cfg.arm)
        self.scenario = load_scenario(cfg.people.scenario, cfg.people.scenarios_file)
        self.people = People(self.sim, self.scenario, cfg.people.body_parts)
        self.perception = (Perception(self.sim, cfg.perception, self.kinematics,
                                      keep_depth_frames=cfg.observation.include_depth_image)
                           if cfg.perception.enabled else None)
        self.max_range_m = (self.perception.max_range_m if self.perception else
                            max((c.max_range_m for c in cfg.perception.cameras), default=4.0))

        self.residual = cfg.controller.action_mode == "residual"
        self.residual_scale = cfg.controller.residual_scale
        self.base_controller = baseline_from_config(cfg, self.kinematics.gravity_torque, self.dt,
                                                    self.cell_volume_rad3)
        self.impact = ImpactMonitor(cfg.impact, {b: p.part for b, p in self.people.part_of_body.items()},
                                    cfg.sim.physics_dt_s,
                                    set(self.people.body_ids) | set(self.people.fixed_body_ids))

        self.obs_slices = obs_slices()
        low, high = self._observation_bounds()
        state_space = spaces.Box(low, high, dtype=np.float32)
        self.dict_observation = cfg.observation.include_depth_image
        if self.dict_observation:
            if self.perception is None:
                raise ValueError("observation.include_depth_image needs perception.enabled: true")
            cam = cfg.perception.cameras[0]
            self.observation_space = spaces.Dict({
                "state": state_space,
                "depth": spaces.Box(0.0, self.max_range_m, shape=(1, cam.height_px, cam.width_px), dtype=np.float32),
            })
        else:
            self.observation_space = state_space
        self._state_space = state_space
        self.action_space = spaces.Box(-1.0, 1.0, shape=(2 * 3,), dtype=np.float32)

        self._q = np.zeros(3)
        self._qdot = np.zeros(3)
        self._distance = 0.0
        self._steps = 0
        self._time_s = 0.0
        self._percept: Percept | None = None
        self._base: Command | None = None
        self._base_action = np.zeros(6)
        self._view = None

    @property
    def joint_state(self) -> tuple[np.ndarray, np.ndarray]:
        """Present joint angles (3,) in rad and speeds (3,) in rad/s (float64 copies)."""
        return self._q.copy(), self._qdot.copy()

    @property
    def base_action(self) -> np.ndarray:
        """The baseline controller's command for the next step (normalised units, (6,))."""
        return self._base_action.copy()

    @property
    def elapsed_steps(self) -> int:
        """Control steps since the last reset."""
        return self._steps

    @property
    def cell_volume_rad3(self) -> float:
        """Volume of one C-space grid cell (rad^3), weighting the C-force sum."""
        if self.perception is not None:
            return float(np.prod(self.perception.grid.step_rad))
        return float(np.prod(self.config.perception.grid_resolution_rad))

    def obstacle_cells_near(self, q: np.ndarray | None = None) -> np.ndarray:
        """Centres (K, 3) in rad of the C-obstacle cells near the current q, from the latest
        depth frames (the CObstacleSource the controllers read). Empty without perception."""
        if self._percept is None:
            return np.empty((0, 3))
        near = self._percept.near
        return self.perception.grid.centres(near.cells[near.in_obstacle])
    # ------------------------------------------------------------------ spaces
    def _observation_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        k = self.kinematics
        slack = 0.2
        speed = self.config.sim.blowup_joint_speed_rad_per_s
        bounds = {
            "joint_angle_rad": (k.lower_limit_rad - slack, k.upper_limit_rad + slack),
            "joint_speed_rad_per_s": (np.full(3, -speed), np.full(3, speed)),
            "stiffness_fraction": (np.zeros(3), np.ones(3)),
            "target_angle_rad": (k.lower_limit_rad, k.upper_limit_rad),
            "d_min_m": (np.array([-self.max_range_m]), np.array([self.max_range_m])),
            "cartesian_distance_m": (np.zeros(1), np.array([self.max_range_m])),
            "cforce_nm": (np.full(3, -CFORCE_OBS_LIMIT_NM), np.full(3, CFORCE_OBS_LIMIT_NM)),
            "base_action": (-np.ones(6), np.ones(6)),
        }
        low = np.concatenate([bounds[name][0] for name, _ in OBS_LAYOUT]).astype(np.float32)
        high = np.concatenate([bounds[name][1] for name, _ in OBS_LAYOUT]).astype(np.float32)
        return low, high

    def _holdable(self, q: np.ndarray) -> np.ndarray:
        """Whether q (N, 3) can be held against gravity at full stiffness, with 20 % margin."""
        lo, hi = self.vsa.torque_range_nm(self.vsa.max_pressure_pa, q)
        g = self.kinematics.gravity_torque(q)
        return np.all((g >= 0.8 * lo) & (g <= 0.8 * hi), axis=-1)

    # ------------------------------------------------------------------ action
    def check_action(self, action: Any) -> np.ndarray:
        """The action as a float array of shape (6,), clipped to [-1, 1].

        Raises ValueError for a wrong shape or non-finite entries.
        """
        a = np.asarray(action, dtype=np.float64)
        if a.shape != self.action_space.shape:
            raise ValueError(f"action has shape {a.shape}; expected {self.action_space.shape}")
        if not np.all(np.isfinite(a)):
            raise ValueError(f"action has non-finite entries at {np.flatnonzero(~np.isfinite(a)).tolist()}: {a}")
        return np.clip(a, -1.0, 1.0)

    def decode_action(self, action: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(desired torque (3,) N*m, desired stiffness (3,) N*m/rad) from a clipped action."""
        s_min = self.config.arm.min_stiffness_fraction
        torque = action[:3] * self.vsa.max_torque_nm
        fraction = s_min + 0.5 * (action[3:] + 1.0) * (1.0 - s_min)
        return torque, fraction * self.vsa.max_stiffness_nm_per_rad

    def encode_action(self, torque_nm: np.ndarray, stiffness_fraction: np.ndarray) -> np.ndarray:
        """Inverse of decode_action (clipped to [-1, 1])."""
        s_min = self.config.arm.min_stiffness_fraction
        u_tau = np.asarray(torque_nm) / self.vsa.max_torque_nm
        u_s = 2.0 * (np.asarray(stiffness_fraction) - s_min) / (1.0 - s_min) - 1.0 if s_min < 1 else np.ones(3)
        return np.clip(np.concatenate([u_tau, u_s]), -1.0, 1.0)

    # ------------------------------------------------------------------ gym API
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        start, _target = self.task.sample(self.np_random)
        self.arm.reset(start)
        self.vsa.reset(1.0, start, self.kinematics.gravity_torque(start))
        self._q, self._qdot = self.arm.joint_state()
        self._distance = self.task.distance_rad(self._q)
        self._steps = 0
        self._time_s = 0.0
        self.people.reset(self.np_random)
        if self.perception is not None:
            self.perception.reset(self.np_random)
        self.impact.reset()
        self.base_controller.reset()
        self._perceive()
        self._update_base_command()
        info = {"start_angle_rad": start.copy(), "target_angle_rad": self.task.target_rad.copy(),
                "distance_to_target_rad": self._distance, **self._percept_info()}
        return self._observation(), info

    def _update_base_command(self) -> None:
        """The baseline controller's command for the present state and percept."""
        self._base = self.base_controller.command(self._q, self._qdot, self.task.target_rad,
                                                  self.obstacle_cells_near())
        self._base_action = self.encode_action(self._base.torque_nm, self._base.stiffness_fraction)

    def _perceive(self) -> None:
        """Capture due camera frames and evaluate the C-obstacle near the current q."""
        if self.perception is None:
            self._percept = None
            return
        self.perception.maybe_capture(self._time_s, self.people.body_ids)
        self._percept = self.perception.percept(self._q)

    def _percept_info(self) -> dict[str, Any]:
        p = self._percept
        if p is None:
            return {"d_min_m": np.inf, "cartesian_distance_m": np.inf, "c_obstacle_cells_near": 0,
                    "frame_time_s": np.nan}
        return {"d_min_m": p.d_min_m, "cartesian_distance_m": p.cartesian_distance_m,
                "c_obstacle_cells_near": int(p.near.in_obstacle.sum()), "frame_time_s": p.frame_time_s}

    def step(self, action):
        a = self.check_action(action)
        base_action = self._base_action
        if self.residual:
            a = np.clip(base_action + self.residual_scale * a, -1.0, 1.0)
        torque_cmd, stiffness_cmd = self.decode_action(a)
        alloc = self.vsa.allocate(torque_cmd, stiffness_cmd, self._q)
        self.vsa.command(alloc)

        blowup = self._run_substeps()
        impact = self.impact.end_step()
        impulse_ns = impact["impulse_ns"]
        self._steps += 1
        base = self._base
        if not blowup:
            self._perceive()
            self._update_base_command()

        q, qdot = self._q, self._qdot
        info: dict[str, Any] = {
            **impact,
            "base_action": base_action.copy(),
            "final_action": a.copy(),
            "cforce_nm": base.cforce_nm.copy(),
            "base_torque_nm": base.torque_nm.copy(),
            "base_stiffness_fraction": base.stiffness_fraction.copy(),
            "torque_command_nm": alloc.torque_nm,
            "stiffness_command_nm_per_rad": alloc.stiffness_nm_per_rad,
            "torque_saturated": alloc.torque_saturated,
            "stiffness_nm_per_rad": self.vsa.stiffness_nm_per_rad.copy(),
            "pressures_pa": np.stack([self.vsa.p1_pa, self.vsa.p2_pa]),
            **self._percept_info(),
        }
        terminated = truncated = False
        if blowup:
            truncated = True
            info["truncation_reason"] = "physics_blowup"
            terms = self.task.reward_terms(self._distance, self._distance, False, impulse_ns)  # no progress
            success = False
        else:
            distance = self.task.distance_rad(q)
            success = self.task.is_success(q, qdot)
            terms = self.task.reward_terms(self._distance, distance, success, impulse_ns)
            self._distance = distance
            terminated = success and self.config.task.terminate_on_success
            if not terminated and self._steps >= self.max_episode_steps:
                truncated = True
                info["truncation_reason"] = "time_limit"
        info.update(terms)
        if terminated or truncated:
            info["episode_impact"] = self.impact.episode.as_dict()
        info["is_success"] = success
        info["distance_to_target_rad"] = self._distance
        reward = float(sum(terms.values()))
        if self.render_mode == "human":
            self.render()
        return self._observation(), reward, terminated, truncated, info

    def _run_substeps(self) -> bool:
        """Advance one control step, feeding contacts to the impact monitor; True if the
        physics blew up. Per physics step: people posed, VSA torque from the planned
        pressures re-applied, one pybullet step, state and contacts read."""
        dt = self.sim.physics_dt_s
        limit = self.config.sim.blowup_joint_speed_rad_per_s
        q, qdot = self._q.tolist(), self._qdot.tolist()
        impact, arm, vsa, sim = self.impact, self.arm, self.vsa, self.sim
        people = self.people if self.people.moving else None
        vsa.plan_substeps(self.substeps, self._lag)
        if people is not None:
            people.plan(self._time_s + dt * np.arange(1, self.substeps + 1))
        blowup = False
        for k in range(self.substeps):
            self._time_s += dt
            if people is not None:
                people.apply(k)
            arm.apply_torques(vsa.substep_torque(k, q, qdot))
            sim.step()
            q, qdot = arm.joint_state_lists()
            contacts = arm.contacts()
            if contacts:
                impact.add_substep(self._time_s, contacts)
            if not all(math.isfinite(v) and abs(v) <= limit for v in qdot) or not all(map(math.isfinite, q)):
                blowup = True
                break
        self._q = np.nan_to_num(np.array(q))
        self._qdot = np.nan_to_num(np.array(qdot))
        return blowup

    def _observation(self) -> np.ndarray:
        parts = {
            "joint_angle_rad": self._q,
            "joint_speed_rad_per_s": self._qdot,
            "stiffness_fraction": self.vsa.stiffness_fraction,
            "target_angle_rad": self.task.target_rad,
            "d_min_m": [self._percept.d_min_m if self._percept else np.inf],
            "cartesian_distance_m": [self._percept.cartesian_distance_m if self._percept else np.inf],
            "cforce_nm": self._base.cforce_nm,
            "base_action": self._base_action,
        }
        obs = np.concatenate([np.asarray(parts[name], dtype=np.float64) for name, _ in OBS_LAYOUT])
        obs = np.clip(np.nan_to_num(obs, posinf=self.max_range_m, neginf=-self.max_range_m),
                      self._state_space.low, self._state_space.high).astype(np.float32)
        if not self.dict_observation:
            return obs
        depth = self.perception.depth_frames[0]
        depth = np.clip(np.nan_to_num(depth, posinf=self.max_range_m), 0.0, self.max_range_m)
        return {"state": obs, "depth": depth[None].astype(np.float32)}

    def render(self):
        if self.render_mode != "rgb_array":
            return None
        rc = self.config.render
        cid = self.sim.id
        if self._view is None:
            view = pb.computeViewMatrixFromYawPitchRoll(
                list(rc.camera_target_m), rc.camera_distance_m, rc.camera_yaw_deg,
                rc.camera_pitch_deg, 0.0, 2, physicsClientId=cid)
            proj = pb.computeProjectionMatrixFOV(50.0, rc.width_px / rc.height_px, 0.05, 10.0,
                                                 physicsClientId=cid)
            self._view = (view, proj)
        _, _, rgba, _, _ = pb.getCameraImage(rc.width_px, rc.height_px, self._view[0], self._view[1],
                                             renderer=pb.ER_TINY_RENDERER, physicsClientId=cid)
        return np.reshape(np.asarray(rgba, dtype=np.uint8), (rc.height_px, rc.width_px, 4))[..., :3].copy()

    def close(self) -> None:
        if getattr(self, "sim", None) is not None:
            self.sim.close()
