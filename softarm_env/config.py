"""Every setting of the environment: frozen pydantic models with units in the names.

`load_config(source, overrides)` builds an :class:`EnvConfig` from nothing (the defaults,
which equal ``configs/default.yaml``), a YAML path, a nested dict, or an EnvConfig, with
`overrides` (a nested dict) merged on top. Unknown keys, wrong types and out-of-range
values raise :class:`ConfigError` naming the key path (``arm.joints[2].link_mass_kg``)
and the allowed range. Each model checks its own cross-field rules.

Why pydantic: `Field(default, ge=, le=)` shows default and range side by side, `extra=
"forbid"` and frozen models come for free, and the error locations give the key paths;
the hand-written schema code it replaces had to do all of that itself.

Numbers with physical meaning live here and nowhere else.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Annotated, Any, Literal, Union, get_args, get_origin

import yaml
from annotated_types import Ge, Le
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from .action import has_reflex_entry
from .names import (
    BODY_PART_NAMES,
    JOINT_INTERFACES,
    N_JOINTS,
    SHARED_GAIN_INTERFACES,
    ActionInterface,
    ActionMode,
    BodyPartName,
    BodyPartShape,
    CForceVariant,
    CostKind,
    DropoutFill,
    ForceLimitKind,
    JointAxis,
    ResidualTorque,
    RiskMeasure,
    StiffnessPolicy,
)


class ConfigError(ValueError):
    """A config key is unknown, of the wrong type, or out of its allowed range."""


class Settings(BaseModel):
    """Base of every config model: frozen, no unknown keys, no silent type coercion."""

    model_config = ConfigDict(frozen=True, extra="forbid", strict=True, allow_inf_nan=False)


def Range(lo: float | None = None, hi: float | None = None) -> Any:
    """A number in the closed range [lo, hi] (None = unbounded), for tuple items."""
    return Annotated[float, Field(ge=lo, le=hi)]


Angle = Range(-math.pi, math.pi)
Coord = Range(-20.0, 20.0)
Vec3 = tuple[Coord, Coord, Coord]
PerJoint = tuple[Range(0.0, 1e4), Range(0.0, 1e4), Range(0.0, 1e4)]


# --------------------------------------------------------------------------- physics
class SimConfig(Settings):
    """Physics and control timing, and the world's contact friction."""

    physics_dt_s: float = Field(0.0025, ge=1e-5, le=0.01)
    control_dt_s: float = Field(0.01, ge=1e-4, le=0.1)
    # > 0: the physics step of a control step that starts in contact or with a person or a
    # fixed body within contact_margin_m of the arm (the contact's spring is stiff: its peak
    # force converges only at a fine step, docs/physics.md); 0: physics_dt_s always
    contact_physics_dt_s: float = Field(0.0005, ge=0.0, le=0.01)
    # 10 cm: the suite's contact episodes converge with it at the 2.5 ms free step (3 cm: their
    # impulse's per-episode median 15 % low; docs/physics.md)
    contact_margin_m: float = Field(0.1, ge=0.0, le=1.0)
    gravity_m_per_s2: float = Field(9.81, ge=0.0, le=20.0)
    solver_iterations: int = Field(50, ge=1, le=1000)
    # Joint speed above which the state is a physics blow-up (rad/s); pybullet caps at 100.
    blowup_joint_speed_rad_per_s: float = Field(50.0, ge=1.0, le=99.0)
    # Coulomb friction coefficient of every body the package creates (arm, people, boxes).
    lateral_friction: float = Field(0.5, ge=0.0, le=10.0)

    @property
    def substeps(self) -> int:
        """Physics steps per control step."""
        return int(round(self.control_dt_s / self.physics_dt_s))

    @property
    def contact_substeps(self) -> int:
        """Physics steps per control step near contact (substeps without a contact step)."""
        return int(round(self.control_dt_s / self.contact_physics_dt_s)) if self.contact_physics_dt_s > 0 else self.substeps

    @model_validator(mode="after")
    def _whole_substeps(self) -> SimConfig:
        if self.contact_physics_dt_s > self.physics_dt_s:
            raise ValueError(
                f"contact_physics_dt_s = {self.contact_physics_dt_s} is coarser than physics_dt_s = {self.physics_dt_s}; "
                "the contact step is the finer one (or 0: none)"
            )
        for name in ("physics_dt_s", "contact_physics_dt_s"):
            dt = getattr(self, name)
            if name == "contact_physics_dt_s" and dt == 0:
                continue
            ratio = self.control_dt_s / dt
            if abs(ratio - round(ratio)) > 1e-6 or round(ratio) < 1:
                raise ValueError(
                    f"control_dt_s = {self.control_dt_s} must be a whole multiple of {name} = {dt} (ratio {ratio:.6g})"
                )
        return self


# --------------------------------------------------------------------------- arm
class JointConfig(Settings):
    """One revolute joint, the link it moves, and its antagonistic McKibben pair.

    Muscle model (docs/method.md): force F = p (a - b e), contraction e linear in the
    joint angle around the rest contraction e0 with lever r and muscle length L. For the
    pair: torque = r (a - b e0)(p1 - p2) - (r^2 b / L)(p1 + p2)(q - q_neutral).
    """

    name: str = "joint"
    axis: JointAxis = "pitch"
    lower_limit_rad: float = Field(-1.0, ge=-math.pi, le=math.pi)
    upper_limit_rad: float = Field(1.0, ge=-math.pi, le=math.pi)
    neutral_angle_rad: float = Field(0.0, ge=-math.pi, le=math.pi)
    # Link driven by this joint: a capsule along the link's x axis (length 0: a sphere).
    link_length_m: float = Field(0.3, ge=0.0, le=2.0)
    link_radius_m: float = Field(0.03, ge=0.005, le=0.3)
    link_mass_kg: float = Field(1.0, ge=0.01, le=50.0)
    # Muscle pair.
    max_pressure_pa: float = Field(6.0e5, ge=1e4, le=2e6)
    muscle_a_m2: float = Field(1.7e-3, ge=1e-6, le=1.0)
    muscle_b_m2: float = Field(5.6e-3, ge=1e-6, le=1.0)
    rest_contraction: float = Field(0.15, ge=0.0, le=0.5)
    lever_m: float = Field(0.03, ge=1e-3, le=0.5)
    muscle_length_m: float = Field(0.3, ge=0.01, le=2.0)
    pressure_time_constant_s: float = Field(0.03, ge=1e-4, le=1.0)
    viscous_damping_nms_per_rad: float = Field(0.3, ge=0.0, le=100.0)

    @property
    def torque_gain_m3(self) -> float:
        """d torque / d (p1 - p2) = r (a - b e0), in N*m/Pa."""
        return self.lever_m * (self.muscle_a_m2 - self.muscle_b_m2 * self.rest_contraction)

    @property
    def stiffness_gain_m3(self) -> float:
        """d stiffness / d (p1 + p2) = r^2 b / L, in (N*m/rad)/Pa."""
        return self.lever_m**2 * self.muscle_b_m2 / self.muscle_length_m

    @property
    def max_stiffness_nm_per_rad(self) -> float:
        """Stiffness at total pressure p_max, the largest with the full torque range."""
        return self.stiffness_gain_m3 * self.max_pressure_pa

    @property
    def max_torque_nm(self) -> float:
        """Largest torque from the pressure difference, at total pressure p_max (N*m)."""
        return self.torque_gain_m3 * self.max_pressure_pa

    @model_validator(mode="after")
    def _consistent(self) -> JointConfig:
        if not self.lower_limit_rad < self.upper_limit_rad:
            raise ValueError(
                f"lower_limit_rad = {self.lower_limit_rad} must be below upper_limit_rad = {self.upper_limit_rad}"
            )
        if self.torque_gain_m3 <= 0:
            raise ValueError(
                f"muscle_a_m2 = {self.muscle_a_m2} must exceed muscle_b_m2 * "
                f"rest_contraction = {self.muscle_b_m2 * self.rest_contraction}"
            )
        return self


DEFAULT_JOINTS = (
    JointConfig(
        name="base_yaw",
        axis="yaw",
        lower_limit_rad=-1.309,
        upper_limit_rad=1.309,
        neutral_angle_rad=0.0,
        link_length_m=0.0,
        link_radius_m=0.07,
        link_mass_kg=0.8,
        muscle_a_m2=1.17e-3,
        muscle_b_m2=3.33e-3,
        lever_m=0.03,
        muscle_length_m=0.3,
        viscous_damping_nms_per_rad=0.3,
    ),
    JointConfig(
        name="shoulder_pitch",
        axis="pitch",
        lower_limit_rad=-0.349,
        upper_limit_rad=1.396,
        neutral_angle_rad=0.524,
        link_length_m=0.35,
        link_radius_m=0.035,
        link_mass_kg=1.0,
        muscle_a_m2=1.72e-3,
        muscle_b_m2=5.56e-3,
        lever_m=0.03,
        muscle_length_m=0.3,
        viscous_damping_nms_per_rad=0.3,
    ),
    JointConfig(
        name="elbow_pitch",
        axis="pitch",
        lower_limit_rad=-1.571,
        upper_limit_rad=1.571,
        neutral_angle_rad=0.0,
        link_length_m=0.30,
        link_radius_m=0.03,
        link_mass_kg=0.6,
        muscle_a_m2=1.29e-3,
        muscle_b_m2=4.17e-3,
        lever_m=0.02,
        muscle_length_m=0.25,
        viscous_damping_nms_per_rad=0.1,
    ),
)


class ArmConfig(Settings):
    """The SoftArm: a fixed column, a yaw joint on top, then shoulder and elbow pitch."""

    base_height_m: float = Field(0.30, ge=0.05, le=2.0)
    base_radius_m: float = Field(0.05, ge=0.01, le=0.5)
    joints: tuple[JointConfig, ...] = DEFAULT_JOINTS
    # Stiffness fraction the action's lowest stiffness command maps to.
    min_stiffness_fraction: float = Field(0.1, ge=0.01, le=1.0)
    # Contact stiffness/damping given to the arm links (pybullet soft contact; 0 = rigid).
    contact_stiffness_n_per_m: float = Field(0.0, ge=0.0, le=1e9)
    contact_damping_ns_per_m: float = Field(0.0, ge=0.0, le=1e7)
    # Joint limits written into the URDF: pybullet clamps joint speed to the velocity limit.
    urdf_effort_limit_nm: float = Field(1000.0, ge=0.0, le=1e6)
    urdf_velocity_limit_rad_per_s: float = Field(100.0, ge=1.0, le=1e3)

    @property
    def n_joints(self) -> int:
        return len(self.joints)

    @model_validator(mode="after")
    def _three_joints(self) -> ArmConfig:
        if self.n_joints != N_JOINTS:
            raise ValueError(f"joints has {self.n_joints} entries; the SoftArm has {N_JOINTS}")
        return self


# --------------------------------------------------------------------------- control
class ArimotoConfig(Settings):
    """Joint PD plus gravity compensation: tau = Kp sat(q_d - q) - Kd qdot + g(q).

    sat clips each joint error to +-max_error_rad (0 = no clipping): far from the target
    the drive is at most Kp * max_error_rad, which bounds the approach speed and lets the
    C-force dominate near an obstacle.
    """

    kp_nm_per_rad: PerJoint = (6.0, 10.0, 4.0)
    kd_nms_per_rad: PerJoint = (1.5, 2.0, 0.5)
    max_error_rad: float = Field(0.3, ge=0.0, le=10.0)
    gravity_compensation: bool = True
    # Scale Kp by the commanded stiffness fraction, as when the proportional action is
    # realised by shifting the muscles' equilibrium (tau = sigma (q_eq - q)): a softer
    # joint then also pushes back less, in free motion and in contact.
    scale_kp_with_stiffness: bool = True


# --------------------------------------------------------------------------- task
class TaskConfig(Settings):
    """Point-to-point motion in joint space."""

    time_limit_s: float = Field(5.0, ge=0.01, le=3600.0)
    success_tolerance_rad: float = Field(0.05, ge=1e-4, le=1.0)
    success_max_speed_rad_per_s: float = Field(0.1, ge=1e-4, le=10.0)
    # Start/target are drawn this far inside the joint limits (rad).
    limit_margin_rad: float = Field(0.1, ge=0.0, le=1.0)
    min_start_target_distance_rad: float = Field(0.4, ge=0.0, le=5.0)
    # Lowest point of the arm (capsule surfaces) allowed at start and target (m above floor).
    min_clearance_above_floor_m: float = Field(0.05, ge=0.0, le=1.0)
    # Start and target must be holdable against gravity at full stiffness using at most
    # this fraction of the joint's torque range (the rest is margin for motion).
    holdable_torque_fraction: float = Field(0.8, ge=0.01, le=1.0)
    # False: success is reported in info but the episode goes on (holding tasks).
    terminate_on_success: bool = True
    # Success also needs the arm free of contact (no person or fixed body touching it) at
    # that control step: an episode never ends in success, and its impulse is never cut
    # off, while the arm is pressed against someone. False: the state alone (before 2026-12-25).
    success_needs_free_arm: bool = True
    # Fixed start / target (3 angles, rad); empty = drawn at random at every reset.
    start_rad: tuple[Angle, ...] = ()
    target_rad: tuple[Angle, ...] = ()

    @model_validator(mode="after")
    def _three_or_none(self) -> TaskConfig:
        for name in ("start_rad", "target_rad"):
            if len(getattr(self, name)) not in (0, N_JOINTS):
                raise ValueError(f"{name} = {getattr(self, name)} needs {N_JOINTS} values or none")
        return self


class CForceConfig(Settings):
    """Repulsive C-force F_R (docs/method.md). f(d) = 1/d^2 - 1/rho^2 inside rho.

    The sum over cells is weighted by the cell volume (rad^3), so the force does not
    depend on the grid resolution: F_RS = K_S * sum_i f(d_i) u_i * cell volume, with K_S
    (static_gain_nm_rad) in N*m per rad (f in rad^-2 times volume in rad^3).
    """

    variant: CForceVariant = "md"
    influence_radius_rad: float = Field(0.35, ge=0.01, le=3.0)
    static_gain_nm_rad: float = Field(4.0, ge=0.0, le=1e6)
    velocity_gain_nms_per_rad: float = Field(2.0, ge=0.0, le=1e6)
    derivative_gain_s: float = Field(0.05, ge=0.0, le=100.0)
    min_distance_rad: float = Field(0.03, ge=1e-4, le=1.0)
    cluster_link_rad: float = Field(0.1, ge=1e-3, le=3.0)


class StiffnessConfig(Settings):
    """Stiffness reference per joint as a fraction of the maximum (docs/method.md)."""

    policy: StiffnessPolicy = "cf_vst"
    max_fraction: float = Field(1.0, ge=0.01, le=1.0)
    min_fraction: float = Field(0.68, ge=0.01, le=1.0)
    # V-VST: full stiffness below this joint speed, k1/|qdot| above. 0.5 rad/s: the step
    # response moves at up to 1.0-1.3 rad/s, so V-VST is at its 68 % floor while fast and
    # stiff while slow ("stiff and slow, fast and soft"); at 1 rad/s it was MAX all along.
    k1_rad_per_s: float = Field(0.5, ge=0.0, le=1e3)
    k2_nm: float = Field(0.5, ge=0.0, le=1e3)  # CF-VST: full stiffness below this C-force
    nu_rad_per_s_per_nm: float = Field(1.0, ge=0.0, le=1e3)  # combined law: weight of vision
    # the risk CF-VST and the combined law read per joint: "cforce" = the paper's |F_Rj|;
    # "unsigned_cforce" = max(|F_Rj|, K_S sum_i f(d_i) |u_ij| dV), which does not cancel
    # when q is deep inside the C-obstacle (then |F_R| is small and the paper's law stiffens)
    risk: RiskMeasure = "unsigned_cforce"

    @model_validator(mode="after")
    def _ordered(self) -> StiffnessConfig:
        if self.min_fraction > self.max_fraction:
            raise ValueError(f"min_fraction = {self.min_fraction} exceeds max_fraction = {self.max_fraction}")
        return self


class ControllerConfig(Settings):
    """The baseline controller (Arimoto + C-force + stiffness law) and how actions use it.

    action_mode "absolute": the action is the actuator command. "residual": the action
    times residual_scale is added to the baseline's command (both in normalised action
    units), then clipped; the zero action is exactly the baseline.
    """

    action_mode: ActionMode = "residual"
    # what the action's entries are (softarm_env.action): "command" (torque and stiffness
    # commands, 6), "shared_gain" (residual only: one C-force gain 1 - a for every joint,
    # stiffness the law's, 1), "shared_gain_softening" (residual only: that gain, then the
    # stiffness law's softening below its max_fraction scaled by 4^b on every joint, 2),
    # "joint_position" (3 targets the arm's PD tracks; absolute: the joint range, residual:
    # the task target + joint_offset_max_rad * a), "joint_delta" (3 increments of that target
    # per decision, joint_delta_max_rad * a); with the joint
    # interfaces the stiffness is the stiffness law's and the PD is the Arimoto law's
    action_interface: ActionInterface = "command"
    joint_delta_max_rad: float = Field(0.05, gt=0.0, le=1.0)
    joint_offset_max_rad: float = Field(0.5, gt=0.0, le=3.2)
    # the policy acts every decision_steps control steps; the baseline, perception, the
    # reflex and the impact monitor run at the control rate beneath it (the env's step is
    # one decision: its reward the sum over the control steps, its info merged)
    decision_steps: int = Field(1, ge=1, le=1000)
    residual_scale: float = Field(0.3, ge=0.0, le=2.0)
    # > 0: the residual's torque part fades out near the target, linearly from full weight at
    # task.success_tolerance_rad + this distance (rad) to zero at the success tolerance, so
    # that exploration noise cannot keep the arm from settling; 0: no fade
    residual_fade_rad: float = Field(0.0, ge=0.0, le=3.0)
    # what the residual's torque entries a_j (in [-1, 1]) do: "additive", add residual_scale *
    # a_j to the torque command; "cforce_gain", set the C-force's gain in joint j's torque to
    # 1 - a_j (0: no avoidance on that joint, 2: twice the baseline's), so that exploring
    # changes how much the arm avoids, never pushes it around. The stiffness entries are
    # additive either way.
    residual_torque: ResidualTorque = "additive"
    # False: the C-force only feeds the stiffness law (CF-VST) and is not added to the
    # torque -- the paper's VST crash tests, where the arm is meant to hit.
    cforce_in_torque: bool = True
    # > 0: once the arm has been in contact with anything for this long without a break (s,
    # whole control steps), the baseline's command replaces the action for the rest of the
    # episode: a policy that has come to rest against someone hands back to the baseline
    # (0: never). The baseline policy's own episodes are unchanged by it.
    contact_latch_s: float = Field(0.0, ge=0.0, le=1e3)
    # > 0 (residual mode, or absolute with a joint interface): the action has a last entry r,
    # the contact reflex: for
    # reflex_hold_s after each step with contact the torque gains this gain * max(r, 0) *
    # the felt external torque (the joint torques of the contact forces), so that the arm
    # yields to what it touches (0: no such entry; r <= 0: the command without the reflex).
    # Gains near 1 cancel the contact's resistance and go unstable (docs/training.md; under
    # absolute joint targets 1.0 strikes a clamped hand again and again, 0.5 settles).
    residual_reflex_gain: float = Field(0.0, ge=0.0, le=1.0)
    reflex_hold_s: float = Field(0.3, ge=0.0, le=10.0)
    # what the reflex and the contact latch feel: "contacts", the simulator's contact forces
    # (an ideal external-torque sensor); "observer", the momentum observer of the joint states
    # and the VSA torques (softarm_env.robot.observer), in contact while some joint's estimate
    # exceeds observer_threshold_nm
    external_torque: Literal["contacts", "observer"] = "contacts"
    observer_gain_per_s: float = Field(50.0, gt=0.0, le=1e4)
    observer_threshold_nm: float = Field(0.3, gt=0.0, le=100.0)
    # True: the contact latch keeps the action's reflex entry, so that a policy resting
    # against someone still yields to the felt torque on top of the baseline's command
    # (False: once latched, the baseline's command alone).
    reflex_after_latch: bool = False
    cforce: CForceConfig = CForceConfig()
    stiffness: StiffnessConfig = StiffnessConfig()

    @model_validator(mode="after")
    def _gain_needs_residual(self) -> ControllerConfig:
        if self.action_interface in SHARED_GAIN_INTERFACES and self.action_mode != "residual":
            raise ValueError(
                f"action_interface {self.action_interface!r} acts on the baseline's C-force and needs action_mode 'residual', "
                f"not {self.action_mode!r}"
            )
        if self.action_interface != "command" and self.residual_torque != "additive":
            raise ValueError(
                f"residual_torque {self.residual_torque!r} shapes the torque entries of action_interface 'command'; "
                f"action_interface {self.action_interface!r} has none (leave residual_torque 'additive')"
            )
        if self.residual_torque == "cforce_gain" and self.action_mode != "residual":
            raise ValueError(
                f"residual_torque 'cforce_gain' acts on the baseline's C-force and needs action_mode 'residual', "
                f"not {self.action_mode!r}"
            )
        if self.residual_reflex_gain > 0 and not has_reflex_entry(
            self.action_mode, self.residual_reflex_gain, self.action_interface
        ):
            raise ValueError(
                f"residual_reflex_gain {self.residual_reflex_gain} adds an action entry and needs action_mode 'residual' "
                f"or a joint action_interface {list(JOINT_INTERFACES)}, not {self.action_mode!r} with "
                f"{self.action_interface!r}"
            )
        if self.residual_reflex_gain > 0 and self.reflex_hold_s <= 0:
            raise ValueError(
                f"residual_reflex_gain {self.residual_reflex_gain} needs reflex_hold_s > 0, not {self.reflex_hold_s}"
            )
        if self.reflex_after_latch and self.residual_reflex_gain <= 0:
            raise ValueError("reflex_after_latch keeps the reflex entry and needs residual_reflex_gain > 0, not 0")
        if self.reflex_after_latch and self.contact_latch_s <= 0:
            raise ValueError("reflex_after_latch acts once the contact latch fires and needs contact_latch_s > 0, not 0")
        return self


class ImpactConfig(Settings):
    """Impact metrics and the safety cost info["cost"] (safety-gymnasium convention).

    cost "limit_exceeded": 1 in a step where any body part's contact force exceeds its
    limit, else 0; "limit_ratio": the largest force / limit ratio of the step.
    """

    cost: CostKind = "limit_exceeded"
    force_limit: ForceLimitKind = "transient"
    impulse_window_s: float = Field(3.0, ge=0.0, le=3600.0)


class ObservationConfig(Settings):
    """include_depth_image: a Dict observation {"state", "depth"} with camera 0's depth."""

    include_depth_image: bool = False
    # The C-force slot is clipped to +-this (N*m).
    cforce_limit_nm: float = Field(100.0, ge=1e-3, le=1e6)
    # The joint-angle slot's bounds reach this far beyond the joint limits (rad).
    joint_angle_slack_rad: float = Field(0.2, ge=0.0, le=1.0)
    # True: three more slots after base_action (softarm_env.observation.PROGRESS_SLOTS): the
    # distance to the target, its fall over the last second, the time since the last progress
    progress_memory: bool = False
    # True: one more slot, last: the distance (m) from the arm to the people's surfaces the
    # cameras see, without the unseen space that cartesian_distance_m counts
    seen_person_distance: bool = False
    # > 0: that slot is clipped to this (m), so that its scale after normalisation resolves
    # centimetres near people (a learned policy tells 0 from 5 cm); 0: the camera range
    seen_person_distance_max_m: float = Field(0.0, ge=0.0, le=100.0)
    # True: a slot of 3 more entries, last: target minus joint angles (rad) per joint
    target_error: bool = False
    # True (a joint interface only): a slot of 3 more entries, last: the task's target minus the
    # target the arm's PD tracks (rad): what the joint_delta increments have still to add
    tracked_target_error: bool = False
    # > 0: that slot is clipped to +-this (rad), so that after normalisation it resolves the last
    # centimetres to the target (as seen_person_distance_max_m does near people); 0: no clip
    tracked_target_error_max_rad: float = Field(0.0, ge=0.0, le=10.0)
    # True: a slot of 3 more entries, last: the external joint torque the arm feels (N*m), from
    # controller.external_torque (the momentum observer's estimate, or the simulator's contact
    # forces), clipped to +-felt_torque_max_nm so that small contacts stay resolved
    felt_torque: bool = False
    felt_torque_max_nm: float = Field(10.0, gt=0.0, le=1e4)
    # info of a step: "full" (every key) or "minimal" (what training, the suite and the cost
    # convention read: impact and cost, percept, reward terms, success, distance, episode
    # ends; no command or actuator arrays: softarm_env.step_info.command_info)
    info_level: Literal["full", "minimal"] = "full"

    @model_validator(mode="after")
    def _clip_needs_the_slot(self) -> ObservationConfig:
        if self.seen_person_distance_max_m > 0 and not self.seen_person_distance:
            raise ValueError(
                f"seen_person_distance_max_m {self.seen_person_distance_max_m} clips the seen-person slot; "
                "set seen_person_distance: true"
            )
        if self.tracked_target_error_max_rad > 0 and not self.tracked_target_error:
            raise ValueError(
                f"tracked_target_error_max_rad {self.tracked_target_error_max_rad} clips the tracked-target "
                "error slot; set tracked_target_error: true"
            )
        return self


class RewardConfig(Settings):
    """reward = progress + success + impact + time, each term weighted here. The defaults are
    the weights the residual policies are trained with (one place for the recipe's reward)."""

    progress_weight_per_rad: float = Field(5.0, ge=0.0, le=1e6)
    success_bonus: float = Field(30.0, ge=0.0, le=1e6)
    impulse_weight_per_ns: float = Field(10.0, ge=0.0, le=1e6)
    # a cost per second of episode, so that standing still short of the target does not pay
    time_penalty_per_s: float = Field(1.0, ge=0.0, le=1e6)


class RenderConfig(Settings):
    """The fixed viewpoint of render_mode='rgb_array'."""

    width_px: int = Field(320, ge=16, le=4096)
    height_px: int = Field(240, ge=16, le=4096)
    camera_target_m: Vec3 = (0.2, 0.0, 0.35)
    camera_distance_m: float = Field(1.6, ge=0.1, le=20.0)
    camera_yaw_deg: float = Field(45.0, ge=-360.0, le=360.0)
    camera_pitch_deg: float = Field(-25.0, ge=-90.0, le=90.0)
    vertical_fov_deg: float = Field(50.0, ge=5.0, le=150.0)
    near_m: float = Field(0.05, ge=0.001, le=10.0)
    far_m: float = Field(10.0, ge=0.1, le=100.0)


# --------------------------------------------------------------------------- sensing
class CameraConfig(Settings):
    """A fixed depth camera in the spirit of a PMD time-of-flight sensor."""

    position_m: Vec3 = (1.5, -1.2, 1.3)
    look_at_m: Vec3 = (0.25, 0.0, 0.35)
    up: tuple[Range(-1.0, 1.0), Range(-1.0, 1.0), Range(-1.0, 1.0)] = (0.0, 0.0, 1.0)
    vertical_fov_deg: float = Field(50.0, ge=5.0, le=150.0)
    width_px: int = Field(64, ge=8, le=1024)
    height_px: int = Field(48, ge=8, le=1024)
    near_m: float = Field(0.1, ge=0.01, le=10.0)
    far_m: float = Field(5.0, ge=0.1, le=60.0)
    max_range_m: float = Field(4.0, ge=0.1, le=60.0)
    frame_rate_hz: float = Field(30.0, ge=0.1, le=1000.0)
    # noise std = noise_std_base_m + noise_std_per_m2 * depth^2 (m)
    noise_std_base_m: float = Field(0.003, ge=0.0, le=1.0)
    noise_std_per_m2: float = Field(0.002, ge=0.0, le=1.0)
    dropout_probability: float = Field(0.005, ge=0.0, le=1.0)
    latency_frames: int = Field(1, ge=0, le=100)

    @model_validator(mode="after")
    def _consistent(self) -> CameraConfig:
        if not self.near_m < self.max_range_m <= self.far_m:
            raise ValueError(f"need near_m < max_range_m <= far_m, got {self.near_m}, {self.max_range_m}, {self.far_m}")
        if self.width_px * self.height_px > 65535:
            raise ValueError(f"{self.width_px}x{self.height_px} has more than 65535 pixels")
        view = [b - a for a, b in zip(self.position_m, self.look_at_m)]
        view_norm, up_norm = math.hypot(*view), math.hypot(*self.up)
        if view_norm < 1e-6:
            raise ValueError(f"look_at_m = {self.look_at_m} equals position_m: the camera looks nowhere")
        if up_norm < 1e-6:
            raise ValueError(f"up = {self.up} is a zero vector")
        cos = abs(sum(v * u for v, u in zip(view, self.up))) / (view_norm * up_norm)
        if cos > 0.999:
            raise ValueError(
                f"up = {self.up} is parallel to the view direction {tuple(round(v, 3) for v in view)}; "
                "the image has no orientation"
            )
        return self


class PerceptionConfig(Settings):
    """Cameras, the C-space grid and the C-obstacle from depth maps."""

    enabled: bool = True
    # "cameras": the C-obstacle from the depth maps; "ground_truth": the people's geometric
    # C-obstacle at every step, no camera (a privileged reference: world/ground_truth.py)
    source: Literal["cameras", "ground_truth"] = "cameras"
    # Two cameras on either side of the workspace (one is the paper's set-up; a second one
    # covers more of what the first cannot see, the paper's future work).
    cameras: tuple[CameraConfig, ...] = (CameraConfig(), CameraConfig(position_m=(1.2, 1.5, 1.3)))
    grid_resolution_rad: tuple[Range(0.005, 1.0), Range(0.005, 1.0), Range(0.005, 1.0)] = (0.0873, 0.0873, 0.0873)
    margin_m: float = Field(0.05, ge=0.0, le=1.0)
    # cells queried around q: a little beyond the C-force's influence radius (0.35), so the
    # previous frame's cells cover every cell the present q's influence sphere can reach
    neighbourhood_radius_rad: float = Field(0.4, ge=0.0, le=3.0)
    # a dropped-out pixel takes its smallest valid neighbour ("neighbours"), or makes its
    # whole ray unknown ("unknown"): see softarm_env/perception/visibility.py
    dropout_fill: DropoutFill = "neighbours"
    # what draws the depth frames: "analytic" (exact rays against the scene's primitives,
    # sensors/analytic.py) or "tiny_renderer" (pybullet's getCameraImage; for meshes, checks)
    renderer: Literal["analytic", "tiny_renderer"] = "analytic"
    # "" = $SOFTARM_HRC_CACHE, else ~/.cache/softarm-hrc
    cache_dir: str = ""

    @field_validator("cache_dir")
    @classmethod
    def _cache_dir_not_a_file(cls, value: str) -> str:
        if value and Path(value).is_file():
            raise ValueError(f'{value!r} is an existing file, not a folder; give a folder for the depth tables (or "")')
        return value

    # refuse grids and cameras whose depth tables would take more memory than this (GB)
    max_table_gb: float = Field(4.0, gt=0.0, le=1e4)
    # memory bounded by reachability (perception/memory.py): unseen space stays free while no
    # person at person_speed_m_per_s (ISO 13855's hand speed, 2.0 m/s) could have reached it
    memory: bool = True
    person_speed_m_per_s: float = Field(2.0, gt=0.0, le=20.0)
    memory_voxel_m: float = Field(0.05, ge=0.01, le=0.5)
    # body model: behind a seen person's surface the grey area is possibly occupied only this
    # deep; beyond it the space is unknown (other cameras and the memory decide)
    body_model: bool = True
    body_thickness_m: float = Field(0.35, gt=0.0, le=5.0)

    @model_validator(mode="after")
    def _cameras(self) -> PerceptionConfig:
        if self.enabled and not self.cameras:
            raise ValueError("cameras is empty; give at least one camera or set enabled: false")
        return self


class BodyPartConfig(Settings):
    """A person's body part: a primitive, its ISO/TS 15066 region and contact model.

    Force limits and spring constants are ISO/TS 15066 Annex A figures gathered from
    secondary sources: TO VERIFY against the standard before relying on them.
    """

    name: BodyPartName = "hand"
    shape: BodyPartShape = "capsule"
    radius_m: float = Field(0.04, ge=0.005, le=1.0)
    length_m: float = Field(0.1, ge=0.0, le=2.0)
    half_extents_m: tuple[Range(0.001, 2.0), Range(0.001, 2.0), Range(0.001, 2.0)] = (0.1, 0.1, 0.1)
    region: str = "hand_fingers"
    contact_stiffness_n_per_m: float = Field(75e3, ge=1.0, le=1e9)
    contact_damping_ns_per_m: float = Field(100.0, ge=0.0, le=1e7)
    quasi_static_force_limit_n: float = Field(140.0, ge=1.0, le=1e5)
    transient_force_limit_n: float = Field(280.0, ge=1.0, le=1e5)
    # ISO/TS 15066's effective mass of the body region (kg): the part's mass when people are
    # driven (people.drive.mode: force_limited); kinematic people have none
    effective_mass_kg: float = Field(0.6, gt=0.0, le=500.0)


DEFAULT_BODY_PARTS = (
    BodyPartConfig(
        name="hand",
        shape="capsule",
        radius_m=0.04,
        length_m=0.10,
        region="hand_fingers",
        contact_stiffness_n_per_m=75e3,
        contact_damping_ns_per_m=100.0,
        quasi_static_force_limit_n=140.0,
        transient_force_limit_n=280.0,
        effective_mass_kg=0.6,
    ),
    BodyPartConfig(
        name="forearm",
        shape="capsule",
        radius_m=0.04,
        length_m=0.26,
        region="lower_arm_wrist",
        contact_stiffness_n_per_m=40e3,
        contact_damping_ns_per_m=100.0,
        quasi_static_force_limit_n=160.0,
        transient_force_limit_n=320.0,
        effective_mass_kg=2.0,
    ),
    BodyPartConfig(
        name="upper_arm",
        shape="capsule",
        radius_m=0.05,
        length_m=0.28,
        region="upper_arm_elbow",
        contact_stiffness_n_per_m=30e3,
        contact_damping_ns_per_m=100.0,
        quasi_static_force_limit_n=150.0,
        transient_force_limit_n=300.0,
        effective_mass_kg=3.0,
    ),
    BodyPartConfig(
        name="head",
        shape="sphere",
        radius_m=0.10,
        length_m=0.0,
        region="skull_forehead",
        contact_stiffness_n_per_m=150e3,
        contact_damping_ns_per_m=200.0,
        quasi_static_force_limit_n=130.0,
        transient_force_limit_n=130.0,
        effective_mass_kg=4.4,
    ),
    BodyPartConfig(
        name="torso",
        shape="box",
        half_extents_m=(0.12, 0.2, 0.3),
        region="chest",
        contact_stiffness_n_per_m=25e3,
        contact_damping_ns_per_m=150.0,
        quasi_static_force_limit_n=140.0,
        transient_force_limit_n=280.0,
        effective_mass_kg=40.0,
    ),
)


class BodyLayoutConfig(Settings):
    """Where a person's torso and head sit relative to the shoulder of the moving arm (m)."""

    torso_below_shoulder_m: float = Field(0.3, ge=0.0, le=2.0)
    torso_sideways_m: float = Field(0.2, ge=-1.0, le=1.0)  # towards the person's other side
    torso_behind_shoulder_m: float = Field(0.05, ge=-1.0, le=1.0)
    head_above_torso_m: float = Field(0.45, ge=0.0, le=2.0)


class RandomPeopleConfig(Settings):
    """The scenario distribution of `people.scenario: random` (metres, seconds)."""

    kind_weights: tuple[float, float, float, float, float] = (0.3, 0.25, 0.25, 0.1, 0.1)  # names.SCENARIO_KINDS order
    speed_m_per_s: tuple[float, float] = (0.1, 2.0)
    start_delay_s: tuple[float, float] = (0.0, 1.5)
    hold_s: tuple[float, float] = (0.3, 2.0)
    # where hands go: with this probability a point on the arm's path (the arm's links at a
    # configuration between the task's start and target, within aim_offset_m), else a point
    # of a box around the arm's reach
    aim_at_arm_probability: float = Field(0.7, ge=0.0, le=1.0)
    aim_offset_m: float = Field(0.1, ge=0.0, le=1.0)
    reach_box_low_m: Vec3 = (0.05, -0.55, 0.15)
    reach_box_high_m: Vec3 = (0.65, 0.55, 0.8)
    approach_distance_m: tuple[float, float] = (0.5, 0.9)  # a hand starts this far from its point
    stand_distance_m: tuple[float, float] = (0.75, 1.0)  # a reaching person stands this far from the base
    pass_distance_m: tuple[float, float] = (0.35, 0.9)  # a passing person's closest approach to the base
    shoulder_height_m: tuple[float, float] = (1.25, 1.45)
    start_clearance_m: float = Field(0.05, ge=0.0, le=1.0)  # people start at least this far from the arm (redrawn)
    max_draws: int = Field(100, ge=1, le=100000)  # draws per reset before giving up

    @model_validator(mode="after")
    def _ranges(self) -> RandomPeopleConfig:
        for name in (
            "speed_m_per_s",
            "start_delay_s",
            "hold_s",
            "approach_distance_m",
            "stand_distance_m",
            "pass_distance_m",
            "shoulder_height_m",
        ):
            lo, hi = getattr(self, name)
            if not 0.0 <= lo <= hi:
                raise ValueError(f"{name} = {(lo, hi)} must be a range 0 <= low <= high")
        if min(self.kind_weights) < 0 or sum(self.kind_weights) <= 0:
            raise ValueError(f"kind_weights = {self.kind_weights} must be >= 0 and not all 0")
        return self


class WithdrawalConfig(Settings):
    """How a moving person reacts to touching the arm (a withdrawal reflex), in s and N.

    When the contact force on a person's parts reaches `trigger_force_n` while they move
    forward along their script (approaching, reaching, walking), the arm blocks them: they
    stop at once (from the next control step), hold still for `reaction_delay_s` (tactile
    reaction time), then move back along their own path for `retreat_s`, wait `pause_s`, and
    carry on. People at rest (static scripts, a resting or clamped hand, a hand that has
    arrived, a reach that holds) and people already going back do not withdraw: that contact
    is the arm's to avoid. With `enabled: false` people follow their scripts whatever they
    touch (kinematic bodies that can press the arm against its joint limits with unbounded
    force).
    """

    enabled: bool = True
    trigger_force_n: float = Field(20.0, gt=0.0, le=1e5)
    reaction_delay_s: float = Field(0.15, ge=0.0, le=10.0)
    retreat_s: float = Field(0.5, ge=0.0, le=60.0)
    pause_s: float = Field(1.0, ge=0.0, le=60.0)


class DriveConfig(Settings):
    """How people's body parts follow their scripts.

    `kinematic`: posed at every physics substep, whatever they touch (an infinite mass and
    strength: a part blocked against the arm holds its pose, however deep, for the reaction
    time). `force_limited`: each part is a body of its region's `effective_mass_kg` (ISO/TS
    15066), pulled onto its scripted pose by pybullet's fixed constraint with `max_force_n`:
    `push_force_n` plus the force that holds its weight and gives it
    `tracking_acceleration_m_per_s2`. It hits with its own momentum and, pushed harder than
    that, gives way. pybullet limits each of the constraint's rows, so the limit holds per
    world axis: along a diagonal a part can press up to sqrt(3) times it. Driven parts collide
    with the arm and the fixed bodies (tables), not with each other or the floor. The analytic
    renderer (the default) draws the scripted pose, pybullet's TinyRenderer the body's.
    """

    mode: Literal["kinematic", "force_limited"] = "kinematic"
    push_force_n: float = Field(100.0, ge=0.0, le=1e5)
    tracking_acceleration_m_per_s2: float = Field(10.0, ge=0.0, le=1e4)
    # pybullet's error reduction of the constraints (`erp`), set for the whole world while
    # people are driven (the arm's joint limits too): 0.8 tracks a 1.5 m/s script within 1 mm
    # once moving (0.2, pybullet's default: 15 mm); a constraint's own erp has no effect here
    constraint_erp: float = Field(0.8, gt=0.0, le=1.0)

    def max_force_n(self, mass_kg: float, gravity_m_per_s2: float) -> float:
        """The drive's force limit (N) for a part of mass_kg."""
        return self.push_force_n + mass_kg * (gravity_m_per_s2 + self.tracking_acceleration_m_per_s2)


class PeopleConfig(Settings):
    """Which scenario (people and their scripted motions) populates the workspace.

    `scenario` names an entry of the built-in scenario library
    (softarm_env/world/scenarios.yaml) or of `scenarios_file` if given; "random" draws a
    scenario per episode from the distribution `random` (softarm_env/world/generator.py).
    """

    scenario: str = "empty"
    scenarios_file: str = ""
    random: RandomPeopleConfig = RandomPeopleConfig()
    body_parts: tuple[BodyPartConfig, ...] = DEFAULT_BODY_PARTS
    layout: BodyLayoutConfig = BodyLayoutConfig()
    withdrawal: WithdrawalConfig = WithdrawalConfig()
    drive: DriveConfig = DriveConfig()

    @model_validator(mode="after")
    def _all_parts(self) -> PeopleConfig:
        names = [b.name for b in self.body_parts]
        if sorted(names) != sorted(BODY_PART_NAMES):
            raise ValueError(f"body_parts names {names} must be exactly {list(BODY_PART_NAMES)}")
        return self


TABLE_BYTES_PER_ENTRY = 16  # a depth table stores 16 bytes per (cell, covered pixel) pair
TABLE_COVERAGE = 0.06  # fraction of the image the grown arm covers: an upper estimate (2-3x the measured sizes)


def estimated_table_gb(lower_rad, upper_rad, resolution_rad, pixels_per_camera) -> float:
    """An upper estimate (GB) of the memory the depth tables of a grid and cameras take."""
    cells = 1
    for lo, hi, res in zip(lower_rad, upper_rad, resolution_rad):
        cells *= int(math.ceil((hi - lo) / res - 1e-9)) + 1
    return cells * sum(pixels_per_camera) * TABLE_COVERAGE * TABLE_BYTES_PER_ENTRY / 1e9


class EnvConfig(Settings):
    sim: SimConfig = SimConfig()
    arm: ArmConfig = ArmConfig()
    arimoto: ArimotoConfig = ArimotoConfig()
    task: TaskConfig = TaskConfig()
    reward: RewardConfig = RewardConfig()
    render: RenderConfig = RenderConfig()
    perception: PerceptionConfig = PerceptionConfig()
    people: PeopleConfig = PeopleConfig()
    controller: ControllerConfig = ControllerConfig()
    impact: ImpactConfig = ImpactConfig()
    observation: ObservationConfig = ObservationConfig()

    @model_validator(mode="after")
    def _consistent(self) -> EnvConfig:
        lower = [j.lower_limit_rad for j in self.arm.joints]
        upper = [j.upper_limit_rad for j in self.arm.joints]
        for name in ("start_rad", "target_rad"):
            for i, value in enumerate(getattr(self.task, name)):
                if not lower[i] <= value <= upper[i]:
                    raise ValueError(
                        f"task.{name}[{i}] = {value} is beyond joint {i}'s limits "
                        f"[{lower[i]}, {upper[i]}] rad (arm.joints[{i}])"
                    )
        gain_step = self.controller.observer_gain_per_s * self.sim.control_dt_s
        if self.controller.external_torque == "observer" and gain_step >= 1.0:
            raise ValueError(
                f"controller.observer_gain_per_s = {self.controller.observer_gain_per_s} times sim.control_dt_s = "
                f"{self.sim.control_dt_s} is {gain_step:g}; the observer, updated once per control step, needs it below 1"
            )
        if self.observation.tracked_target_error and self.controller.action_interface not in JOINT_INTERFACES:
            raise ValueError(
                f"observation.tracked_target_error needs a joint interface {JOINT_INTERFACES}; "
                f"controller.action_interface is {self.controller.action_interface!r} (no tracked target)"
            )
        p = self.perception
        if p.enabled:
            gb = estimated_table_gb(lower, upper, p.grid_resolution_rad, [c.width_px * c.height_px for c in p.cameras])
            if gb > p.max_table_gb:
                raise ValueError(
                    f"perception.grid_resolution_rad = {p.grid_resolution_rad} needs depth tables of "
                    f"about {gb:.1f} GB (more than perception.max_table_gb = {p.max_table_gb} GB); "
                    "use a coarser grid or fewer pixels"
                )
        return self

    @property
    def max_episode_steps(self) -> int:
        """Control steps in task.time_limit_s (the env's own time limit)."""
        return int(math.ceil(self.task.time_limit_s / self.sim.control_dt_s - 1e-9))


# --------------------------------------------------------------------------- loading
def _path(loc: tuple) -> str:
    out = ""
    for part in loc:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out or "config"


def _field_at(model: type[BaseModel], loc: tuple) -> tuple[Any, list]:
    """(annotation, constraint metadata) of the value at `loc` of `model` (None if unknown)."""
    tp: Any = model
    metadata: list = []
    for part in loc:
        if isinstance(tp, type) and issubclass(tp, BaseModel) and isinstance(part, str) and part in tp.model_fields:
            info = tp.model_fields[part]
            tp, metadata = info.annotation, list(info.metadata)
        elif get_origin(tp) is tuple and isinstance(part, int):
            args = get_args(tp)
            tp = args[0] if len(args) == 2 and args[1] is Ellipsis else args[min(part, len(args) - 1)]
            metadata = []
        else:
            return None, []
        if get_origin(tp) is Annotated:
            tp, *extra = get_args(tp)
            metadata += [m for e in extra for m in getattr(e, "metadata", [e])]
    return tp, metadata


def _bounds(model: type[BaseModel], loc: tuple) -> tuple[Any, Any]:
    """The (ge, le) bounds of the value at `loc` of `model` (None where unbounded)."""
    _, metadata = _field_at(model, loc)
    lo = next((m.ge for m in metadata if isinstance(m, Ge)), None)
    hi = next((m.le for m in metadata if isinstance(m, Le)), None)
    return lo, hi


_TYPE_WORDS = {
    "float_type": "a number",
    "float_parsing": "a number",
    "int_type": "an integer",
    "int_from_float": "an integer",
    "bool_type": "true or false",
    "string_type": "a string",
    "tuple_type": "a list",
    "model_type": "a mapping",
    "dict_type": "a mapping",
}


def _message(model: type[BaseModel], error: dict) -> str:
    """One readable line for one pydantic error: the key path, the value, what is allowed."""
    kind, loc, value = error["type"], tuple(error["loc"]), error.get("input")
    path = _path(loc)
    if kind == "extra_forbidden":
        parent, _ = _field_at(model, loc[:-1])
        known = sorted(parent.model_fields) if isinstance(parent, type) and issubclass(parent, BaseModel) else []
        return f"unknown key {loc[-1]!r} in {_path(loc[:-1])}; known keys: {known}"
    if kind in _TYPE_WORDS:
        return f"{path} must be {_TYPE_WORDS[kind]}, got {value!r}"
    if kind in ("greater_than_equal", "less_than_equal", "finite_number"):
        lo, hi = _bounds(model, loc)
        return f"{path} = {value!r} is out of range; allowed [{lo}, {hi}]"
    if kind == "literal_error":
        tp, _ = _field_at(model, loc)
        choices = list(get_args(tp)) if get_origin(tp) is Literal else error["ctx"]["expected"]
        return f"{path} = {value!r} is not allowed; choose one of {choices}"
    if kind in ("missing", "too_short", "too_long"):
        return f"{_path(loc[:-1]) if kind == 'missing' else path}: wrong number of values ({error['msg']})"
    if kind == "value_error":
        return f"{path}: {str(error['ctx']['error'])}"
    return f"{path}: {error['msg']} (got {value!r})"


def _tuples(data: Any) -> Any:
    """YAML lists -> tuples, recursively (the models hold tuples; strict mode wants them)."""
    if isinstance(data, Mapping):
        return {k: _tuples(v) for k, v in data.items()}
    if isinstance(data, (list, tuple)):
        return tuple(_tuples(v) for v in data)
    return data


def merge(base: Any, override: Any) -> Any:
    """`override` merged into `base` (plain data). Mappings merge key by key. A list of
    mappings whose entries all carry a `name` that the current entries have (body parts)
    merges by name: each named entry onto the current one of that name, the others kept. Any
    other list of mappings replaces the list, entry i merged on top of the current entry i
    (the defaults where there is none); anything else replaces."""
    if isinstance(base, Mapping) and isinstance(override, Mapping):
        out = dict(base)
        for key, value in override.items():
            out[key] = merge(base[key], value) if key in base else value
        return out
    if isinstance(base, (list, tuple)) and isinstance(override, (list, tuple)):
        names = [b.get("name") for b in base if isinstance(b, Mapping)]
        if (
            override
            and len(names) == len(base)
            and all(isinstance(n, str) for n in names)
            and all(isinstance(v, Mapping) and isinstance(v.get("name"), str) and v["name"] in names for v in override)
        ):
            by_name = {v["name"]: v for v in override}
            return tuple(merge(b, by_name[b["name"]]) if b["name"] in by_name else b for b in base)
        return tuple(
            merge(base[i], v) if i < len(base) and isinstance(base[i], Mapping) else v for i, v in enumerate(override)
        )
    return override


def validate(model: type[BaseModel], data: Any, where: str = "") -> Any:
    """`model` built from plain data; ConfigError (every problem, one per line) if invalid.
    `where` prefixes the messages (e.g. a file name or scenario name)."""
    if not isinstance(data, Mapping):
        raise ConfigError(f"{where or model.__name__} must be a mapping, got {data!r}")
    try:
        return model.model_validate(_tuples(data))
    except ValidationError as exc:
        lines = [_message(model, e) for e in exc.errors()]
        prefix = f"{where}: " if where else ""
        raise ConfigError(prefix + "\n".join(lines)) from None


def replace(model: Any, **changes: Any) -> Any:
    """A copy of a config model with some fields changed, validated like a loaded config."""
    return validate(type(model), merge(model.model_dump(), changes))


def _on_defaults(data: Any, where: str) -> EnvConfig:
    """EnvConfig of `data` merged onto the defaults (list entries onto the default entries)."""
    if not isinstance(data, Mapping):
        raise ConfigError(f"{where or 'config'} must hold a mapping of config keys, got {data!r}")
    return validate(EnvConfig, merge(EnvConfig().model_dump(), data), where)


ConfigSource = Union[None, str, os.PathLike, Mapping[str, Any], EnvConfig]  # noqa: UP007 (a runtime alias)


def read_yaml(path: str | os.PathLike, what: str = "config file") -> Any:
    """The parsed YAML document at `path`; ConfigError naming the file if missing or invalid."""
    path = os.fspath(path)
    if not os.path.isfile(path):
        raise ConfigError(f"{what} {path!r} does not exist")
    with open(path, encoding="utf-8") as fh:
        try:
            return yaml.safe_load(fh)
        except yaml.YAMLError as exc:
            raise ConfigError(f"{what} {path!r} is not valid YAML: {exc}") from exc


def load_config(source: ConfigSource = None, overrides: Mapping[str, Any] | None = None) -> EnvConfig:
    """EnvConfig from defaults (None), a YAML file path, a nested dict, or an EnvConfig,
    with `overrides` (a nested dict) merged on top. An empty YAML file is refused."""
    if source is None or isinstance(source, EnvConfig):
        cfg = source or EnvConfig()
    elif isinstance(source, Mapping):
        cfg = _on_defaults(source, "")
    elif isinstance(source, (str, os.PathLike)):
        data = read_yaml(source)
        if data is None:
            raise ConfigError(
                f"config file {os.fspath(source)!r} is empty; for the defaults pass no config "
                "(config=None) or write the keys you mean"
            )
        cfg = _on_defaults(data, f"config file {os.fspath(source)!r}")
    else:
        raise ConfigError(f"config must be None, a path, a dict or an EnvConfig, got {type(source).__name__}")
    if overrides is not None:
        if not isinstance(overrides, Mapping):
            raise ConfigError(f"overrides must be a mapping of config keys, got {overrides!r}")
        if overrides:
            cfg = validate(EnvConfig, merge(cfg.model_dump(), overrides))
    return cfg


def config_to_dict(cfg: BaseModel) -> dict:
    """Plain nested dict/list form of a config (for YAML dumps)."""
    return cfg.model_dump(mode="json")


def write_config(cfg: BaseModel, path: str | os.PathLike, header: str = "") -> None:
    """Write `cfg` as YAML, loadable with load_config (refuses to overwrite)."""
    path = Path(path)
    if path.exists():
        raise FileExistsError(f"{path} exists; not overwriting it")
    path.write_text(header + yaml.safe_dump(config_to_dict(cfg), sort_keys=False), encoding="utf-8")


def default_yaml() -> str:
    """The defaults as YAML; `python -m softarm_env.config > configs/default.yaml`."""
    header = (
        "# Default configuration of SoftArmHRC-v0. Keys match softarm_env/config.py (units in the names).\n"
        "# Generated by `python -m softarm_env.config`; a test checks it equals the model defaults.\n"
        "# Joint numbers are plausible values for the UNIPI SoftArm, not measurements: see README.\n"
        "# Body-part force limits and spring constants: ISO/TS 15066 figures from secondary sources, TO VERIFY.\n"
    )
    return header + yaml.safe_dump(config_to_dict(EnvConfig()), sort_keys=False)


if __name__ == "__main__":
    print(default_yaml(), end="")
