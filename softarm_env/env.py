"""SoftArmHRCEnv: the SoftArm with variable-stiffness joints among people, as a Gymnasium env.

The env composes its parts; a step is one decision of the policy: the action is checked and
held (StepCommander.decide) for controller.decision_steps control steps, each of them
    the step's command (StepCommander: the action with the baseline's command, the latch,
    the reflex) -> decode -> allocate pressures -> the physics step (sim.contact_physics_dt_s
    in or near contact, else sim.physics_dt_s) -> robot substeps (people posed, VSA torque re-applied, contacts to the impact monitor)
    -> the commander feels the step (latch, reflex: the simulator's contact forces or the
    momentum observer, controller.external_torque) and the people its contacts (withdrawal)
    -> perceive (cameras due, C-obstacle near q) -> baseline's next command -> reward terms;
then observe. The decision's reward is the sum over its control steps, its info merged
(`step_info.merge_step_infos`). The env owns its time limit (task.time_limit_s); the
registry adds no TimeLimit wrapper.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium.utils import EzPickle

from .action import codec_from_config
from .commander import commander_from_config
from .config import ConfigSource, config_to_dict, load_config, merge
from .control import Command, baseline_from_config
from .impact import ImpactMonitor
from .names import N_ACTIONS
from .observation import PROGRESS_STEP_RAD, Readings, camera_range_m, observation_space, observation_spec
from .progress import ProgressMemory
from .robot import SoftArmRobot
from .robot.observer import ContactSensing
from .sensors import NO_PERCEPT, ObstacleCentres
from .sim import PhysicsClient
from .step_info import command_info, episode_end_info, merge_step_infos
from .task import PointToPointTask
from .variants import preset
from .world import People
from .world.ground_truth import make_perception


class SoftArmHRCEnv(gym.Env, EzPickle):
    """Point-to-point motion of the 3-DOF SoftArm (VSA joints) among people. Action: the action
    interface's Box (`softarm_env.action`); observation: the slots of `softarm_env.observation`
    (or a Dict with camera 0's depth). A pickle or copy rebuilds a fresh env (reset it);
    `reset(options={"start_rad": ..., "target_rad": ...})` sets one episode's task."""

    metadata = {"render_modes": ["rgb_array", "human"], "render_fps": 100}

    def __init__(
        self, config: ConfigSource = None, render_mode: str | None = None, overrides: dict | None = None, variant: str = ""
    ) -> None:
        super().__init__()
        self._closed, self._needs_reset = False, True
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode={render_mode!r} is not one of {self.metadata['render_modes']}")
        # a registered variant's preset on the given config, under the overrides
        cfg = self.config = load_config(config, merge(preset(variant), overrides or {}) if variant else overrides)
        # a pickle or copy rebuilds from the resolved config (no file paths to go stale)
        EzPickle.__init__(self, config=config_to_dict(cfg), render_mode=render_mode)
        self.render_mode = render_mode
        self.control_dt_s, self.decision_steps = cfg.sim.control_dt_s, cfg.controller.decision_steps
        self.dt = self.control_dt_s * self.decision_steps  # s per env.step (one decision)
        self.metadata = {**type(self).metadata, "render_fps": max(1, round(1.0 / self.dt))}
        self.max_episode_steps, self._full_info = cfg.max_episode_steps, cfg.observation.info_level == "full"
        s = cfg.sim
        self.sim = PhysicsClient(s.physics_dt_s, s.gravity_m_per_s2, s.solver_iterations, gui=(render_mode == "human"))
        self.robot = SoftArmRobot(self.sim, cfg.arm, cfg.sim, cfg.task.holdable_torque_fraction)
        kin = self.robot.kinematics
        self.task = PointToPointTask(cfg.task, cfg.reward, kin, self.robot.holdable)
        self.people = People.from_config(self.sim, cfg.people, cfg.sim.lateral_friction, kin.reach_sphere())
        self.perception = make_perception(self.sim, cfg, kin, self.people) if cfg.perception.enabled else None
        self.max_range_m = camera_range_m(cfg)
        self.codec = codec_from_config(cfg, self.robot.vsa.max_torque_nm, self.robot.vsa.max_stiffness_nm_per_rad)
        self.base_controller = baseline_from_config(cfg, kin.gravity_torque, self.control_dt_s, self.cell_volume_rad3)
        parts = {b: p.part for b, p in self.people.part_of_body.items()}
        impact_bodies = set(self.people.body_ids) | set(self.people.fixed_body_ids)
        self.impact = ImpactMonitor(cfg.impact, parts, impact_bodies)
        self.obs_spec = observation_spec(cfg)
        self.progress = ProgressMemory(self.control_dt_s, step_rad=PROGRESS_STEP_RAD)
        self.obs_slices, self.action_space = self.obs_spec.slices, self.codec.space
        self.observation_space = observation_space(self.obs_spec, cfg, self.perception is not None, self.max_range_m)
        self._steps, self._time_s, self._distance, self._in_contact = 0, 0.0, 0.0, False
        self.commander = commander_from_config(cfg, self.codec, self.base_controller, kin.lower_limit_rad, kin.upper_limit_rad)
        self.contact_sensing = ContactSensing.from_config(self.robot, cfg.controller)
        self._percept, self._centres = None, ObstacleCentres()  # the latest Percept, its C-obstacle cells
        self._base = Command(np.zeros(3), np.ones(3), np.zeros(3))
        self._base_action = np.zeros(N_ACTIONS)

    # ------------------------------------------------------------------ accessors
    @property
    def joint_state(self) -> tuple[np.ndarray, np.ndarray]:
        """Present joint angles (3,) in rad and speeds (3,) in rad/s (float64 copies)."""
        return self.robot.q.copy(), self.robot.qdot.copy()

    @property
    def base_action(self) -> np.ndarray:
        """The baseline controller's command for the next step (normalised units, (6,))."""
        return self._base_action.copy()

    @property
    def elapsed_steps(self) -> int:
        """Control steps since the last reset (decision_steps per env.step, fewer at an episode's end)."""
        return self._steps

    @property
    def cell_volume_rad3(self) -> float:
        """Volume of one C-space grid cell (rad^3), weighting the C-force sum."""
        grid = self.perception.grid.step_rad if self.perception is not None else self.config.perception.grid_resolution_rad
        return float(np.prod(grid))

    def obstacle_cells_near(self, q: np.ndarray | None = None) -> np.ndarray:
        """Centres (K, 3) in rad of the C-obstacle cells near the present q, from the latest depth
        frames (the CObstacleSource the controllers read; read-only). Empty without perception."""
        return self._centres(self._percept, self.perception.grid if self.perception is not None else None)

    # ------------------------------------------------------------------ gym API
    def _check_open(self) -> None:
        if self._closed:
            raise RuntimeError("this SoftArmHRC env is closed; make a new one with gym.make")

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        self._check_open()
        chosen = self.task.check_options(options)
        super().reset(seed=seed)
        start, _target = self.task.sample(self.np_random, chosen.get("start_rad"), chosen.get("target_rad"))
        self._needs_reset = True  # until this reset has finished
        self.robot.reset(start)
        self._distance = self.task.distance_rad(self.robot.q)
        self.progress.reset(self._distance)
        self._steps, self._time_s, self._in_contact = 0, 0.0, False
        self.people.reset(self.np_random, self.robot.body.body_id, self.robot.kinematics.path_points_m(start, _target))
        if self.perception is not None:
            self.perception.reset(self.np_random)
        self.impact.reset()
        self.commander.reset(self.robot.q)
        self.contact_sensing.reset()
        self.base_controller.reset()
        self._perceive_and_plan()
        self._needs_reset = False
        info = {"start_angle_rad": start.copy(), "target_angle_rad": self.task.target_rad.copy(), "scenario": self.people.kind}
        info |= {"distance_to_target_rad": self._distance, "base_action": self._base_action.copy()}
        info |= (self._percept or NO_PERCEPT).info()
        return self._observation(), info

    def step(self, action):
        self._check_open()
        if self._needs_reset:
            raise gym.error.ResetNeeded("call reset() before step()")
        self.commander.decide(action)
        info, reward = None, 0.0
        for _ in range(self.decision_steps):
            step_reward, terminated, truncated, step_info = self._control_step()
            reward, info = reward + step_reward, step_info if info is None else merge_step_infos(info, step_info)
            if terminated or truncated:
                break
        if self.render_mode == "human":
            self.render()
        return self._observation(), reward, terminated, truncated, info

    # ------------------------------------------------------------------ parts of a step
    def _control_step(self) -> tuple[float, bool, bool, dict[str, Any]]:
        """One control step under the held action: (reward, terminated, truncated, info)."""
        base_action, base, q = self._base_action, self._base, self.robot.q
        command = self.commander.command(base, base_action, self._distance, q, self.robot.qdot, self.task.target_rad)
        alloc = self.robot.command(*self.codec.decode(command))
        self._choose_physics_step()
        people = self.people if self.people.moving else None
        if people is not None:
            people.plan(self._time_s + self.robot.physics_dt_s * np.arange(1, self.robot.substeps + 1))
        self._time_s, blowup = self.robot.run_control_step(
            self._time_s, people.apply if people else None, self.impact.add_substep
        )
        touched = self.impact.step_peak_by_body_n
        impact = self.impact.end_step()
        in_contact = self._in_contact = impact["peak_contact_force_n"] > 0.0
        self.commander.feel(*self.contact_sensing.feel(in_contact))
        if self.people.moving:
            self.people.feel(self._time_s, touched)
        self._steps += 1
        if not blowup:
            self._perceive_and_plan()
        q, qdot = self.robot.q, self.robot.qdot
        distance = self._distance if blowup else self.task.distance_rad(q)
        success = not blowup and self.task.is_success(q, qdot, in_contact)
        terms = self.task.reward_terms(self._distance, distance, success, impact["impulse_ns"], self.control_dt_s)
        self._distance = distance
        self.progress.update(distance)
        terminated = success and self.config.task.terminate_on_success
        reason = "physics_blowup" if blowup else None
        if reason is None and not terminated and self._steps >= self.max_episode_steps:
            reason = "time_limit"
        info: dict[str, Any] = {
            **impact,
            **(command_info(base_action, command, base, alloc, self.robot.vsa) if self._full_info else {}),
            **(self._percept or NO_PERCEPT).info(),
            **terms,
            "is_success": success,
            "distance_to_target_rad": self._distance,
        }
        if terminated or reason is not None:
            info.update(episode_end_info(reason, self.impact.episode, self.people.withdrawals, self.commander.latch.latched))
        return float(sum(terms.values())), terminated, reason is not None, info

    def _perceive_and_plan(self) -> None:
        """Capture due camera frames, evaluate the C-obstacle near q, and compute the
        baseline controller's command for the present state."""
        q, qdot = self.robot.q, self.robot.qdot
        if self.perception is not None:
            self.perception.maybe_capture(self._time_s, self.people.body_ids, self.robot.body.body_id, q)
            self._percept = self.perception.percept(q)
        self._base = self.base_controller.command(q, qdot, self.task.target_rad, self.obstacle_cells_near())
        self._base_action = self.codec.encode(self._base.torque_nm, self._base.stiffness_fraction)

    def _choose_physics_step(self) -> None:
        """The contact physics step (sim.contact_physics_dt_s) for a control step that starts
        in contact or with a person or fixed body within sim.contact_margin_m of the arm."""
        if (sim := self.config.sim).contact_physics_dt_s > 0:
            margin_m = sim.contact_margin_m
            self.robot.use_contact_step(self._in_contact or self.people.near(self.robot.body.body_id, margin_m))

    def _observation(self):
        p = self._percept or NO_PERCEPT
        robot, base = self.robot, self._base
        readings = Readings(
            robot.q, robot.qdot, robot.stiffness_fraction, self.task.target_rad, p.d_min_m, p.cartesian_distance_m,
            base.cforce_nm, self._base_action, seen_person_distance_m=p.seen_person_distance_m, **self.progress.readings(),
            joint_target_rad=self.commander.joint_target_rad(self.task.target_rad) if self.commander.joint else None,
            felt_torque_nm=self.contact_sensing.torque_nm,
        )  # fmt: skip
        obs = self.obs_spec.assemble(readings)
        if not self.config.observation.include_depth_image:
            return obs
        depth = np.clip(np.nan_to_num(self.perception.depth_frames[0], posinf=self.max_range_m), 0.0, self.max_range_m)
        return {"state": obs, "depth": depth[None].astype(np.float32)}

    def render(self):
        self._check_open()
        if self.render_mode != "rgb_array":
            return None
        return self.sim.render_orbit(self.config.render)

    def close(self) -> None:
        """Free the physics world; safe to call more than once."""
        if getattr(self, "sim", None) is not None:
            self.sim.close()
        self._closed = True
