"""The action codec: what an action of SoftArmHRC-v0 means and how it becomes a command.

An action is Box[-1, 1]^6 in *normalised command units*: per joint a torque command u_tau
(tau = u_tau * max torque) and a stiffness command u_s (fraction = s_min + (u_s + 1)/2
(1 - s_min)). In "residual" mode the command is clip(base + beta * action, -1, 1), base the
baseline controller's command in the same units; in "absolute" mode it is the action.
With residual_torque "cforce_gain" the torque entries a_j instead set the C-force's gain
1 - a_j in joint j's torque: u_tau = clip((tau_base - a_j F_R,j) / max torque), tau_base the
base's torque before clipping (a = 0: the baseline).
Other action interfaces (controller.action_interface): "shared_gain", one entry a, the
C-force gain 1 - a of every joint, the stiffness the baseline's; "shared_gain_softening", two
entries (a, b), that gain and the stiffness law's softening scaled by 4^b on every joint: the
stiffness command u_base - (4^b - 1)(u_max - u_base), u_max the command of the law's maximum
fraction, so that b acts only where the law softens (near people: CF-VST) and b = 0 is the
baseline (b > 0 softer, down to the arm's minimum); "joint_position" and
"joint_delta", three entries that set the target the arm's PD tracks
(softarm_env.commander, which decides every step's command).
With controller.residual_reflex_gain k > 0 (residual mode, or absolute mode with a joint
interface) the action has a last entry r:
the torque command gains k max(r, 0) tau_ext / max torque, tau_ext the contact reflex's
held external torque (softarm_env.control.reflex; r <= 0: no reflex, the command as without it).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, get_args

import numpy as np
from gymnasium import spaces

from .names import (
    JOINT_INTERFACES,
    N_ACTIONS,
    N_JOINTS,
    SHARED_GAIN_INTERFACES,
    ActionInterface,
    ActionMode,
    ResidualTorque,
)

# the entries each interface's action has before the reflex entry
INTERFACE_SIZES: dict[str, int] = {
    "command": N_ACTIONS,
    "shared_gain": 1,
    "shared_gain_softening": 2,
    "joint_position": N_JOINTS,
    "joint_delta": N_JOINTS,
}
INTERFACE_MEANINGS: dict[str, str] = {
    "command": "torque commands of joints 1-3, then stiffness commands",
    "shared_gain": "the C-force gain residual of every joint",
    "shared_gain_softening": "the C-force gain residual of every joint, then the stiffness law's softening exponent",
    "joint_position": "joint-position targets of joints 1-3",
    "joint_delta": "joint-position target increments of joints 1-3",
}


# "shared_gain_softening": b in [-1, 1] scales the stiffness law's softening by this ** b
SOFTENING_BASE = 4.0


class ActionCodec:
    """check -> mix with the base command -> decode to (torque N*m, stiffness N*m/rad)."""

    def __init__(
        self,
        max_torque_nm: np.ndarray,
        max_stiffness_nm_per_rad: np.ndarray,
        min_stiffness_fraction: float,
        mode: ActionMode,
        residual_scale: float,
        fade_start_rad: float = 0.0,
        fade_length_rad: float = 0.0,
        residual_torque: ResidualTorque = "additive",
        cforce_in_torque: bool = True,
        reflex_gain: float = 0.0,
        interface: ActionInterface = "command",
        law_max_stiffness_fraction: float = 1.0,
    ) -> None:
        self.max_torque_nm = np.asarray(max_torque_nm, float)
        self.max_stiffness_nm_per_rad = np.asarray(max_stiffness_nm_per_rad, float)
        self.min_stiffness_fraction = float(min_stiffness_fraction)
        self.mode = mode
        self.residual = mode == "residual"
        self.residual_scale = float(residual_scale)
        # the torque part of the residual fades to zero near the target (controller.residual_fade_rad)
        self.fade_start_rad = float(fade_start_rad)
        self.fade_length_rad = float(fade_length_rad)
        if residual_torque not in get_args(ResidualTorque):
            raise ValueError(f"residual_torque {residual_torque!r} is not one of {list(get_args(ResidualTorque))}")
        if interface not in INTERFACE_SIZES:
            raise ValueError(f"action interface {interface!r} is not one of {list(INTERFACE_SIZES)}")
        self.interface = interface
        self.n_main = INTERFACE_SIZES[interface]  # entries before the reflex entry
        self.softening = interface == "shared_gain_softening"  # its 2nd entry scales the law's softening
        self.cforce_gain = residual_torque == "cforce_gain" or interface in SHARED_GAIN_INTERFACES
        # the gain scales the C-force inside the base's torque (none with cforce_in_torque False)
        self.cforce_share = 1.0 if cforce_in_torque else 0.0
        if not (np.isfinite(reflex_gain) and reflex_gain >= 0):
            raise ValueError(f"reflex_gain {reflex_gain!r} must be a finite number >= 0")
        self.reflex = has_reflex_entry(mode, reflex_gain, interface)  # a last action entry
        self.reflex_gain = float(reflex_gain) if self.reflex else 0.0
        # the command of the stiffness law's maximum fraction, from which its softening is measured
        self.law_max_command = float(self.stiffness_command(np.asarray(law_max_stiffness_fraction)))
        self.space = spaces.Box(-1.0, 1.0, shape=(self.n_main + self.reflex,), dtype=np.float32)

    def check(self, action: Any) -> np.ndarray:
        """The action as a float64 array (the interface's entries, then the reflex's if any), clipped to [-1, 1] (Gymnasium's convention for
        finite out-of-range values). ValueError for a wrong shape, a complex, non-numeric or
        non-finite entry, naming it."""
        if isinstance(action, (Mapping, str, bytes)):
            raise ValueError(
                f"an action is an array of {self.space.shape[0]} real numbers in [-1, 1] "
                f"({INTERFACE_MEANINGS[self.interface]}{', then the reflex' if self.reflex else ''}), "
                f"not a {type(action).__name__}: {action!r}"
            )
        raw = np.asarray(action)
        if raw.dtype.kind not in "biuf":
            raise ValueError(f"action must be real numbers, got dtype {raw.dtype}: {action!r}")
        a = raw.astype(np.float64)
        if a.shape != self.space.shape:
            entry = " with the reflex entry (controller.residual_reflex_gain > 0)" if self.reflex else ""
            raise ValueError(
                f"action has shape {a.shape}; expected {self.space.shape} for action_interface {self.interface!r}{entry}"
            )
        if not np.isfinite(a).all():
            raise ValueError(f"action has non-finite entries at {np.flatnonzero(~np.isfinite(a)).tolist()}: {a}")
        return _clip_unit(a)

    def torque_gain(self, distance_to_target_rad: float) -> float:
        """The weight in [0, 1] of the residual's torque part at this joint-space distance to
        the target: 0 within fade_start_rad, rising linearly to 1 over fade_length_rad (1
        everywhere when fade_length_rad is 0)."""
        if self.fade_length_rad <= 0.0:
            return 1.0
        return min(max((distance_to_target_rad - self.fade_start_rad) / self.fade_length_rad, 0.0), 1.0)

    def mix(
        self,
        base_command: np.ndarray,
        action: np.ndarray,
        distance_to_target_rad: float = np.inf,
        cforce_nm: np.ndarray | None = None,
        base_torque_nm: np.ndarray | None = None,
        reflex_nm: np.ndarray | None = None,
    ) -> np.ndarray:
        """The command (6,) an already checked action gives on top of the base command
        (distance_to_target_rad in rad sets the torque part's fade, see torque_gain). With
        "cforce_gain" the torque part is (base_torque_nm - w a F_R) / max torque, clipped:
        base_torque_nm (3,) the base's torque before clipping, cforce_nm (3,) the C-force in it.
        With the reflex channel, reflex_nm (3,) N*m: the reflex's held external torque. With
        "shared_gain_softening" the stiffness part is the base's, softened (see softened)."""
        if not self.residual:
            return action
        reflex, action = (action[self.n_main], action[: self.n_main]) if self.reflex else (0.0, action)
        softening = action[1] if self.softening else None
        if self.interface in SHARED_GAIN_INTERFACES:  # one gain for every joint; the stiffness the base's,
            action = np.concatenate([np.full(N_JOINTS, action[0]), np.zeros(N_JOINTS)])  # then softened
        if not self.cforce_gain:
            if self.fade_length_rad > 0.0:
                action = action.copy()
                action[:N_JOINTS] *= self.torque_gain(distance_to_target_rad)
            command = base_command + self.residual_scale * action
        else:
            if cforce_nm is None or base_torque_nm is None:
                raise ValueError(
                    'residual_torque "cforce_gain" needs the base torque and its C-force (base_torque_nm, cforce_nm)'
                )
            weight = self.torque_gain(distance_to_target_rad) * self.cforce_share
            command = base_command + self.residual_scale * action
            torque = np.asarray(base_torque_nm, float) - weight * action[:N_JOINTS] * cforce_nm
            command[:N_JOINTS] = torque / self.max_torque_nm
        if softening is not None:
            command[N_JOINTS:] = self.softened(command[N_JOINTS:], softening)
        return self.add_reflex(command, reflex, reflex_nm)

    def softened(self, base_stiffness_command: np.ndarray, exponent: float) -> np.ndarray:
        """The stiffness command (3,) with the law's softening below its maximum scaled by
        SOFTENING_BASE ** exponent (exponent 0: exactly the base command; clipped later)."""
        u = np.asarray(base_stiffness_command, float)
        depth = np.maximum(self.law_max_command - u, 0.0)
        return u - (SOFTENING_BASE**exponent - 1.0) * depth

    def add_reflex(self, command: np.ndarray, reflex: float, reflex_nm: np.ndarray | None) -> np.ndarray:
        """command (6,) with the reflex's torque added, gain * max(reflex, 0) * reflex_nm (3,)
        N*m / max torque (none for reflex <= 0 or reflex_nm None), clipped to [-1, 1]."""
        command = np.asarray(command, float)
        if reflex > 0.0 and reflex_nm is not None:
            command = command.copy()
            command[:N_JOINTS] += self.reflex_gain * reflex * np.asarray(reflex_nm, float) / self.max_torque_nm
        return _clip_unit(command)

    def decode(self, command: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(desired torque (3,) N*m, desired stiffness (3,) N*m/rad) from a command in [-1, 1]."""
        s_min = self.min_stiffness_fraction
        torque = command[:N_JOINTS] * self.max_torque_nm
        fraction = s_min + 0.5 * (command[N_JOINTS:] + 1.0) * (1.0 - s_min)
        return torque, fraction * self.max_stiffness_nm_per_rad

    def encode(self, torque_nm: np.ndarray, stiffness_fraction: np.ndarray) -> np.ndarray:
        """The command (6,) for a torque (N*m) and a stiffness fraction, clipped to [-1, 1]
        (inverse of decode inside the range)."""
        u_tau = np.asarray(torque_nm) / self.max_torque_nm
        u_s = np.broadcast_to(self.stiffness_command(np.asarray(stiffness_fraction)), (N_JOINTS,))
        return np.clip(np.concatenate([u_tau, u_s]), -1.0, 1.0)

    def stiffness_command(self, stiffness_fraction: np.ndarray) -> np.ndarray:
        """The stiffness command in [-1, 1] of a fraction of the maximum stiffness, unclipped
        (1 everywhere if the arm has one stiffness); decode's inverse. The one formula, so that
        encode and the softening's zero (the law's maximum) agree bit for bit."""
        s_min = self.min_stiffness_fraction
        if s_min >= 1:
            return np.ones_like(stiffness_fraction, dtype=float)
        return 2.0 * (stiffness_fraction - s_min) / (1.0 - s_min) - 1.0

    def action_for(self, command: np.ndarray, base_command: np.ndarray) -> np.ndarray:
        """The action (6,) that makes the env apply `command` given the base command (in
        residual mode clipped to +-1, i.e. within +-beta of the base; the reflex entry 0);
        action_interface "command" only."""
        if self.interface != "command":
            raise ValueError(f"action_for maps commands to actions of action_interface 'command', not {self.interface!r}")
        if not self.residual:
            return np.asarray(command, float)
        if self.residual_scale == 0:
            return np.zeros(self.space.shape)
        action = np.clip((np.asarray(command) - base_command) / self.residual_scale, -1.0, 1.0)
        return np.append(action, 0.0) if self.reflex else action


def joint_position_target(action: np.ndarray, lower_rad: np.ndarray, upper_rad: np.ndarray) -> np.ndarray:
    """The joint target (rad) of an absolute joint_position action in [-1, 1]: the joint range."""
    return lower_rad + 0.5 * (action + 1.0) * (upper_rad - lower_rad)


def joint_position_action(target_rad: np.ndarray, lower_rad: np.ndarray, upper_rad: np.ndarray) -> np.ndarray:
    """The absolute joint_position action that targets target_rad (the inverse of joint_position_target)."""
    return 2.0 * (target_rad - lower_rad) / (upper_rad - lower_rad) - 1.0


def _clip_unit(x: np.ndarray) -> np.ndarray:
    """np.clip(x, -1, 1) for a finite float array, without np.clip's dispatch overhead."""
    return np.minimum(np.maximum(x, -1.0), 1.0)


def has_reflex_entry(mode: ActionMode, reflex_gain: float, interface: ActionInterface = "command") -> bool:
    """Whether the action has the last, reflex entry: with a gain > 0, in residual mode or in
    absolute mode with a joint interface (the PD's torque gains the reflex's; an absolute
    "command" action is the command itself)."""
    return reflex_gain > 0 and (mode == "residual" or interface in JOINT_INTERFACES)


def action_size(cfg) -> int:
    """The number of action entries an EnvConfig's env takes: its interface's, plus 1 with the reflex."""
    c = cfg.controller
    return INTERFACE_SIZES[c.action_interface] + int(
        has_reflex_entry(c.action_mode, c.residual_reflex_gain, c.action_interface)
    )


def codec_from_config(cfg, max_torque_nm: np.ndarray, max_stiffness_nm_per_rad: np.ndarray) -> ActionCodec:
    """The action codec an EnvConfig describes (the residual's torque fades out from the
    success tolerance over controller.residual_fade_rad)."""
    return ActionCodec(
        max_torque_nm,
        max_stiffness_nm_per_rad,
        cfg.arm.min_stiffness_fraction,
        cfg.controller.action_mode,
        cfg.controller.residual_scale,
        fade_start_rad=cfg.task.success_tolerance_rad,
        fade_length_rad=cfg.controller.residual_fade_rad,
        residual_torque=cfg.controller.residual_torque,
        cforce_in_torque=cfg.controller.cforce_in_torque,
        reflex_gain=cfg.controller.residual_reflex_gain,
        interface=cfg.controller.action_interface,
        law_max_stiffness_fraction=cfg.controller.stiffness.max_fraction,
    )
