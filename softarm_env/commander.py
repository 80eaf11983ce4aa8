"""The step's command: one place that decides what the actuators are told at a control step.

From the baseline's command, the policy's action (held for a decision of
controller.decision_steps control steps), the contact latch and the contact reflex:
    latched   -> the baseline's command (with the reflex, if reflex_after_latch)
    "command" / "shared_gain" / "shared_gain_softening" -> the codec's mix of the action with the baseline's command
    "joint_position" / "joint_delta" -> the PD toward the action's target (plus the C-force in
                 residual mode) at the stiffness law's stiffness
then the reflex's torque on top. The commander owns the latch and the reflex; the env tells it
what each step felt (`feel`).
"""

from __future__ import annotations

import numpy as np

from .action import ActionCodec, joint_position_target
from .control import BaselineController, Command
from .control.reflex import ContactReflex
from .names import JOINT_INTERFACES
from .progress import ContactLatch


class StepCommander:
    """decide(action) once per decision -> command(...) once per control step -> feel(...)."""

    def __init__(
        self,
        codec: ActionCodec,
        controller: BaselineController,
        lower_rad: np.ndarray,
        upper_rad: np.ndarray,
        latch: ContactLatch,
        reflex: ContactReflex | None,
        reflex_after_latch: bool = False,
        joint_delta_max_rad: float = 0.05,
        joint_offset_max_rad: float = 0.5,
    ) -> None:
        self.codec, self.controller = codec, controller
        self.lower_rad, self.upper_rad = np.asarray(lower_rad, float), np.asarray(upper_rad, float)
        self.latch, self.reflex, self.reflex_after_latch = latch, reflex, reflex_after_latch
        self.delta_max_rad, self.offset_max_rad = float(joint_delta_max_rad), float(joint_offset_max_rad)
        self.joint = codec.interface in JOINT_INTERFACES
        self.reset(np.zeros(3))

    def reset(self, q: np.ndarray) -> None:
        """A new episode at joint angles q (rad): no latch, no reflex, the tracked target at q
        (absolute joint_delta) or no offset (residual)."""
        self.latch.reset()
        if self.reflex is not None:
            self.reflex.reset()
        self._tracked = np.asarray(q, float).copy() if not self.codec.residual else np.zeros(3)
        self._action = np.zeros(self.codec.space.shape)

    def decide(self, action) -> np.ndarray:
        """Check a decision's action (ValueError naming a bad one) and hold it; a joint_delta
        action moves the tracked target (or offset) once here, clipped to the joint limits
        (or to +-joint_offset_max_rad)."""
        a = self.codec.check(action)
        if self.codec.interface == "joint_delta":
            step = self.delta_max_rad * a[:3]
            if self.codec.residual:
                self._tracked = np.clip(self._tracked + step, -self.offset_max_rad, self.offset_max_rad)
            else:
                self._tracked = np.clip(self._tracked + step, self.lower_rad, self.upper_rad)
        self._action = a
        return a

    def joint_target_rad(self, task_target_rad: np.ndarray) -> np.ndarray:
        """The target (3,) rad the PD tracks under a joint interface's held action."""
        a = self._action[:3]
        if self.codec.interface == "joint_position":
            if self.codec.residual:
                q_d = task_target_rad + self.offset_max_rad * a
            else:
                q_d = joint_position_target(a, self.lower_rad, self.upper_rad)
        else:
            q_d = task_target_rad + self._tracked if self.codec.residual else self._tracked
        return np.clip(q_d, self.lower_rad, self.upper_rad)

    def command(
        self,
        base: Command,
        base_action: np.ndarray,
        distance_rad: float,
        q: np.ndarray,
        qdot: np.ndarray,
        task_target_rad: np.ndarray,
    ) -> np.ndarray:
        """The control step's command (6,) in normalised units under the held action."""
        action, codec = self._action, self.codec
        reflex_nm = None if self.reflex is None else self.reflex.torque_nm
        reflex = action[codec.n_main] if codec.reflex else 0.0
        if self.latch.latched:  # the baseline's command (absolute: as BaselinePolicy sends it, float32)
            command = base_action.copy() if codec.residual else base_action.astype(np.float32).astype(float)
            return codec.add_reflex(command, reflex, reflex_nm) if self.reflex_after_latch else command
        if not self.joint:
            return codec.mix(base_action, action, distance_rad, base.cforce_nm, base.torque_nm, reflex_nm)
        torque = self.controller.track(q, qdot, self.joint_target_rad(task_target_rad), base, cforce=codec.residual)
        return codec.add_reflex(codec.encode(torque, base.stiffness_fraction), reflex, reflex_nm)

    def feel(self, in_contact: bool, external_torque_nm: np.ndarray | None) -> None:
        """A control step later: whether the arm touched anything, and the felt external torque."""
        self.latch.update(in_contact)
        if self.reflex is not None:
            self.reflex.update(in_contact, external_torque_nm)


def commander_from_config(cfg, codec: ActionCodec, controller: BaselineController, lower_rad, upper_rad) -> StepCommander:
    """The StepCommander an EnvConfig describes (latch and reflex timed in control steps)."""
    c, dt = cfg.controller, cfg.sim.control_dt_s
    return StepCommander(
        codec,
        controller,
        lower_rad,
        upper_rad,
        ContactLatch(c.contact_latch_s, dt),
        ContactReflex(c.reflex_hold_s, dt) if codec.reflex else None,
        c.reflex_after_latch,
        c.joint_delta_max_rad,
        c.joint_offset_max_rad,
    )
