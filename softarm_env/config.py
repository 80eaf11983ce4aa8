"""Every setting of the environment, as frozen dataclasses with units in the names.

`load_config(source)` builds an :class:`EnvConfig` from nothing (the defaults, which equal
``configs/default.yaml``), a YAML path, or a nested dict of overrides. Unknown keys and
out-of-range values raise :class:`ConfigError` naming the key path and the allowed range.

Numbers with physical meaning live here and nowhere else.
"""

from __future__ import annotations

import dataclasses
import math
import os
from dataclasses import dataclass, field
from typing import Any, Mapping, Union, get_args, get_origin, get_type_hints

import yaml


class ConfigError(ValueError):
    """A config key is unknown, of the wrong type, or out of its allowed range."""


def _rng(lo: float | None = None, hi: float | None = None, *, choices: tuple = ()) -> dict:
    """Field metadata: closed range [lo, hi] (None = unbounded) or a set of choices."""
    return {"range": (lo, hi), "choices": choices}


def _f(default: Any, lo: float | None = None, hi: float | None = None, choices: tuple = ()):
    return field(default=default, metadata=_rng(lo, hi, choices=choices))


# --------------------------------------------------------------------------- physics
@dataclass(frozen=True)
class SimConfig:
    """Physics and control timing."""

    physics_dt_s: float = _f(0.001, 1e-5, 0.01)
    control_dt_s: float = _f(0.01, 1e-4, 0.1)
    gravity_m_per_s2: float = _f(9.81, 0.0, 20.0)
    solver_iterations: int = _f(50, 1, 1000)
    # Joint speed above which the state is a physics blow-up (rad/s); pybullet caps at 100.
    blowup_joint_speed_rad_per_s: float = _f(50.0, 1.0, 99.0)

    @property
    def substeps(self) -> int:
        """Physics steps per control step."""
        return int(round(self.control_dt_s / self.physics_dt_s))


# --------------------------------------------------------------------------- arm
@dataclass(frozen=True)
class JointConfig:
    """One revolute joint, the link it moves, and its antagonistic McKibben pair.

    Muscle model (method.md section 2): force F = p (a - b e), contraction e linear in the
    joint angle around the rest contraction e0 with lever r and muscle length L. For the
    pair: torque = r (a - b e0)(p1 - p2) - (r^2 b / L)(p1 + p2)(q - q_neutral).
    """

    name: str = "joint"
    axis: str = _f("pitch", choices=("yaw", "pitch"))
    lower_limit_rad: float = _f(-1.0, -math.pi, math.pi)
    upper_limit_rad: float = _f(1.0, -math.pi, math.pi)
    neutral_angle_rad: float = _f(0.0, -math.pi, math.pi)
    # Link driven by this joint: a capsule along the link's x axis (yaw links: a sphere).
    link_length_m: float = _f(0.3, 0.0, 2.0)
    link_radius_m: float = _f(0.03, 0.005, 0.3)
    link_mass_kg: float = _f(1.0, 0.01, 50.0)
    # Muscle pair.
    max_pressure_pa: float = _f(6.0e5, 1e4, 2e6)
    muscle_a_m2: float = _f(1.7e-3, 1e-6, 1.0)
    muscle_b_m2: float = _f(5.6e-3, 1e-6, 1.0)
    rest_contraction: float = _f(0.15, 0.0, 0.5)
    lever_m: float = _f(0.03, 1e-3, 0.5)
    muscle_length_m: float = _f(0.3, 0.01, 2.0)
    pressure_time_constant_s: float = _f(0.03, 1e-4, 1.0)
    viscous_damping_nms_per_rad: float = _f(0.3, 0.0, 100.0)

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


def _default_joints() -> tuple[JointConfig, ...]:
    return (
        JointConfig(name="base_yaw", axis="yaw", lower_limit_rad=-1.309, upper_limit_rad=1.309,
                    neutral_angle_rad=0.0, link_length_m=0.0, link_radius_m=0.07,
                    link_mass_kg=0.8, muscle_a_m2=1.17e-3, muscle_b_m2=3.33e-3,
                    lever_m=0.03, muscle_length_m=0.3, viscous_damping_nms_per_rad=0.3),
        JointConfig(name="shoulder_pitch", axis="pitch", lower_limit_rad=-0.349,
                    upper_limit_rad=1.396, neutral_angle_rad=0.524, link_length_m=0.35,
                    link_radius_m=0.035, link_mass_kg=1.0, muscle_a_m2=1.72e-3,
                    muscle_b_m2=5.56e-3, lever_m=0.03, muscle_length_m=0.3,
                    viscous_damping_nms_per_rad=0.3),
        JointConfig(name="elbow_pitch", axis="pitch", lower_limit_rad=-1.571,
                    upper_limit_rad=1.571, neutral_angle_rad=0.0, link_length_m=0.30,
                    link_radius_m=0.03, link_mass_kg=0.6, muscle_a_m2=1.29e-3,
                    muscle_b_m2=4.17e-3, lever_m=0.02, muscle_length_m=0.25,
                    viscous_damping_nms_per_rad=0.1),
    )


@dataclass(frozen=True)
class ArmConfig:
    """The SoftArm: a fixed column, a yaw joint on top, then shoulder and elbow pitch."""

    base_height_m: float = _f(0.30, 0.05, 2.0)
    base_radius_m: float = _f(0.05, 0.01, 0.5)
    joints: tuple[JointConfig, ...] = field(default_factory=_default_joints)
    # Stiffness fraction the action's lowest stiffness command maps to.
    min_stiffness_fraction: float = _f(0.1, 0.01, 1.0)
    # Contact stiffness/damping given to the arm links (pybullet soft contact).
    contact_stiffness_n_per_m: float = _f(0.0, 0.0, 1e9)
    contact_damping_ns_per_m: float = _f(0.0, 0.0, 1e7)

    @property
    def n_joints(self) -> int:
        return len(self.joints)


# --------------------------------------------------------------------------- control
@dataclass(frozen=True)
class ArimotoConfig:
    """Joint PD plus gravity compensation: tau = Kp sat(q_d - q) - Kd qdot + g(q).

    sat clips each joint error to +-max_error_rad (0 = no clipping): far from the target
    the drive is at most Kp * max_error_rad, which bounds the approach speed and lets the
    C-force dominate near an obstacle.
    """

    kp_nm_per_rad: tuple[float, ...] = _f((6.0, 10.0, 4.0), 0.0, 1e4)
    kd_nms_per_rad: tuple[float, ...] = _f((1.5, 2.0, 0.5), 0.0, 1e3)
    max_error_rad: float = _f(0.3, 0.0, 10.0)
    gravity_compensation: bool = True
    # Scale Kp by the commanded stiffness fraction, as when the proportional action is
    # realised by shifting the muscles' equilibrium (tau = sigma (q_eq - q)): a softer
    # joint then also pushes back less, in free motion and in contact.
    scale_kp_with_stiffness: bool = True


# --------------------------------------------------------------------------- task
@dataclass(frozen=True)
class TaskConfig:
    """Point-to-point motion in joint space."""

    time_limit_s: float = _f(5.0, 0.01, 3600.0)
    success_tolerance_rad: float = _f(0.05, 1e-4, 1.0)
    success_max_speed_rad_per_s: float = _f(0.1, 1e-4, 10.0)
    # Start/target are drawn this far inside the joint limits (rad).
    limit_margin_rad: float = _f(0.1, 0.0, 1.0)
    min_start_target_distance_rad: float = _f(0.4, 0.0, 5.0)
    # Lowest point of the arm (capsule surfaces) allowed at start and target (m above floor).
    min_clearance_above_floor_m: float = _f(0.05, 0.0, 1.0)
    # False: success is reported in info but the episode goes on (holding tasks).
    terminate_on_success: bool = True
    # Fixed start / target (3 angles, rad); empty = drawn at random at every reset.
    start_rad: tuple[float, ...] = _f((), -math.pi, math.pi)
    target_rad: tuple[float, ...] = _f((), -math.pi, math.pi)


@dataclass(frozen=True)
class CForceConfig:
    """Repulsive C-force F_R (method.md section 4). f(d) = 1/d^2 - 1/rho^2 inside rho.

    The sum over cells is weighted by the cell volume (rad^3), so the force does not
    depend on the grid resolution: F_RS = K_S * sum_i f(d_i) u_i * cell volume, with K_S
    (static_gain_nm_rad) in N*m per rad (f in rad^-2 times volume in rad^3).
    """

    variant: str = _f("md", choices=("none", "static", "md", "pd", "cog"))
    influence_radius_rad: float = _f(0.35, 0.01, 3.0)
    static_gain_nm_rad: float = _f(4.0, 0.0, 1e6)
    velocity_gain_nms_per_rad: float = _f(2.0, 0.0, 1e6)
    derivative_gain_s: float = _f(0.05, 0.0, 100.0)
    min_distance_rad: float = _f(0.03, 1e-4, 1.0)
    cluster_link_rad: float = _f(0.1, 1e-3, 3.0)


@dataclass(frozen=True)
class StiffnessConfig:
    """Stiffness reference per joint as a fraction of the maximum (method.md section 5)."""

    policy: str = _f("cf_vst", choices=("max", "min", "v_vst", "cf_vst", "combined"))
    max_fraction: float = _f(1.0, 0.01, 1.0)
    min_fraction: float = _f(0.68, 0.01, 1.0)
    k1_rad_per_s: float = _f(1.0, 0.0, 1e3)   # V-VST: full stiffness below this joint speed
    k2_nm: float = _f(0.5, 0.0, 1e3)          # CF-VST: full stiffness below this C-force
    nu_rad_per_s_per_nm: float = _f(1.0, 0.0, 1e3)  # combined law: weight of vision


@dataclass(frozen=True)
class ControllerConfig:
    """The baseline controller (Arimoto + C-force + stiffness law) and how actions use it.

    action_mode "absolute": the action is the actuator command. "residual": the action
    times residual_scale is added to the baseline's command (both in normalised action
    units), then clipped; the zero action is exactly the baseline.
    """

    action_mode: str = _f("residual", choices=("absolute", "residual"))
    residual_scale: float = _f(0.3, 0.0, 2.0)
    # False: the C-force only feeds the stiffness law (CF-VST) and is not added to the
    # torque -- the paper's VST crash tests, where the arm is meant to hit.
    cforce_in_torque: bool = True
    cforce: CForceConfig = field(default_factory=CForceConfig)
    stiffness: StiffnessConfig = field(default_factory=StiffnessConfig)


@dataclass(frozen=True)
class ImpactConfig:
    """Impact metrics and the safety cost info["cost"] (safety-gymnasium convention).

    cost "limit_exceeded": 1 in a step where any body part's contact force exceeds its
    limit, else 0; "limit_ratio": the largest force / limit ratio of the step.
    """

    cost: str = _f("limit_exceeded", choices=("limit_exceeded", "limit_ratio"))
    force_limit: str = _f("transient", choices=("transient", "quasi_static"))
    impulse_window_s: float = _f(3.0, 0.0, 3600.0)


@dataclass(frozen=True)
class ObservationConfig:
    """include_depth_image: a Dict observation {"state", "depth"} with camera 0's depth."""

    include_depth_image: bool = False


@dataclass(frozen=True)
class RewardConfig:
    """reward = progress + success + impact, each term weighted here."""

    progress_weight_per_rad: float = _f(1.0, 0.0, 1e6)
    success_bonus: float = _f(10.0, 0.0, 1e6)
    impulse_weight_per_ns: float = _f(1.0, 0.0, 1e6)


@dataclass(frozen=True)
class RenderConfig:
    """The fixed viewpoint of render_mode='rgb_array'."""

    width_px: int = _f(320, 16, 4096)
    height_px: int = _f(240, 16, 4096)
    camera_target_m: tuple[float, ...] = _f((0.2, 0.0, 0.35), -10.0, 10.0)
    camera_distance_m: float = _f(1.6, 0.1, 20.0)
    camera_yaw_deg: float = _f(45.0, -360.0, 360.0)
    camera_pitch_deg: float = _f(-25.0, -90.0, 90.0)


# --------------------------------------------------------------------------- sensing
@dataclass(frozen=True)
class CameraConfig:
    """A fixed depth camera in the spirit of a PMD time-of-flight sensor."""

    position_m: tuple[float, ...] = _f((1.5, -1.2, 1.3), -20.0, 20.0)
    look_at_m: tuple[float, ...] = _f((0.25, 0.0, 0.35), -20.0, 20.0)
    up: tuple[float, ...] = _f((0.0, 0.0, 1.0), -1.0, 1.0)
    vertical_fov_deg: float = _f(50.0, 5.0, 150.0)
    width_px: int = _f(64, 8, 1024)
    height_px: int = _f(48, 8, 1024)
    near_m: float = _f(0.1, 0.01, 10.0)
    far_m: float = _f(5.0, 0.1, 60.0)
    max_range_m: float = _f(4.0, 0.1, 60.0)
    frame_rate_hz: float = _f(30.0, 0.1, 1000.0)
    # noise std = noise_std_base_m + noise_std_per_m2 * depth^2 (m)
    noise_std_base_m: float = _f(0.003, 0.0, 1.0)
    noise_std_per_m2: float = _f(0.002, 0.0, 1.0)
    dropout_probability: float = _f(0.005, 0.0, 1.0)
    latency_frames: int = _f(1, 0, 100)


@dataclass(frozen=True)
class PerceptionConfig:
    """Cameras, the C-space grid and the C-obstacle from depth maps."""

    enabled: bool = True
    # Two cameras on either side of the workspace (one is the paper's set-up; a second one
    # shrinks the grey areas, the paper's future work, and avoids most stuck states).
    cameras: tuple[CameraConfig, ...] = field(default_factory=lambda: (
        CameraConfig(), CameraConfig(position_m=(1.2, 1.5, 1.3))))
    grid_resolution_rad: tuple[float, ...] = _f((0.0873, 0.0873, 0.0873), 0.005, 1.0)
    margin_m: float = _f(0.05, 0.0, 1.0)
    # cells queried around q: a little beyond the C-force's influence radius (0.35), so the
    # previous frame's cells cover every cell the present q's influence sphere can reach
    neighbourhood_radius_rad: float = _f(0.4, 0.0, 3.0)
    # "" = $SOFTARM_HRC_CACHE, else ~/.cache/softarm-hrc
    cache_dir: str = ""


@dataclass(frozen=True)
class BodyPartConfig:
    """A person's body part: a primitive, its ISO/TS 15066 region and contact model.

    Force limits and spring constants are ISO/TS 15066 Annex A figures gathered from
    secondary sources: TO VERIFY against the standard before relying on them.
    """

    name: str = "hand"
    shape: str = _f("capsule", choices=("capsule", "sphere", "box"))
    radius_m: float = _f(0.04, 0.005, 1.0)
    length_m: float = _f(0.1, 0.0, 2.0)
    half_extents_m: tuple[float, ...] = _f((0.1, 0.1, 0.1), 0.001, 2.0)
    region: str = "hand_fingers"
    contact_stiffness_n_per_m: float = _f(75e3, 1.0, 1e9)
    contact_damping_ns_per_m: float = _f(100.0, 0.0, 1e7)
    quasi_static_force_limit_n: float = _f(140.0, 1.0, 1e5)
    transient_force_limit_n: float = _f(280.0, 1.0, 1e5)


BODY_PART_NAMES = ("hand", "forearm", "upper_arm", "head", "torso")


def _default_body_parts() -> tuple[BodyPartConfig, ...]:
    return (
        BodyPartConfig(name="hand", shape="capsule", radius_m=0.04, length_m=0.10, region="hand_fingers",
                       contact_stiffness_n_per_m=75e3, contact_damping_ns_per_m=100.0,
                       quasi_static_force_limit_n=140.0, transient_force_limit_n=280.0),
        BodyPartConfig(name="forearm", shape="capsule", radius_m=0.04, length_m=0.26, region="lower_arm_wrist",
                       contact_stiffness_n_per_m=40e3, contact_damping_ns_per_m=100.0,
                       quasi_static_force_limit_n=160.0, transient_force_limit_n=320.0),
        BodyPartConfig(name="upper_arm", shape="capsule", radius_m=0.05, length_m=0.28, region="upper_arm_elbow",
                       contact_stiffness_n_per_m=30e3, contact_damping_ns_per_m=100.0,
                       quasi_static_force_limit_n=150.0, transient_force_limit_n=300.0),
        BodyPartConfig(name="head", shape="sphere", radius_m=0.10, length_m=0.0, region="skull_forehead",
                       contact_stiffness_n_per_m=150e3, contact_damping_ns_per_m=200.0,
                       quasi_static_force_limit_n=130.0, transient_force_limit_n=130.0),
        BodyPartConfig(name="torso", shape="box", half_extents_m=(0.12, 0.2, 0.3), region="chest",
                       contact_stiffness_n_per_m=25e3, contact_damping_ns_per_m=150.0,
                       quasi_static_force_limit_n=140.0, transient_force_limit_n=280.0),
    )


@dataclass(frozen=True)
class PeopleConfig:
    """Which scenario (people and their scripted motions) populates the workspace.

    `scenario` names an entry of the built-in scenario library (softarm_env/scenarios.yaml)
    or of `scenarios_file` if given.
    """

    scenario: str = "empty"
    scenarios_file: str = ""
    body_parts: tuple[BodyPartConfig, ...] = field(default_factory=_default_body_parts)


@dataclass(frozen=True)
class EnvConfig:
    sim: SimConfig = field(default_factory=SimConfig)
    arm: ArmConfig = field(default_factory=ArmConfig)
    arimoto: ArimotoConfig = field(default_factory=ArimotoConfig)
    task: TaskConfig = field(default_factory=TaskConfig)
    reward: RewardConfig = field(default_factory=RewardConfig)
    render: RenderConfig = field(default_factory=RenderConfig)
    perception: PerceptionConfig = field(default_factory=PerceptionConfig)
    people: PeopleConfig = field(default_factory=PeopleConfig)
    controller: ControllerConfig = field(default_factory=ControllerConfig)
    impact: ImpactConfig = field(default_factory=ImpactConfig)
    observation: ObservationConfig = field(default_factory=ObservationConfig)

    @property
    def max_episode_steps(self) -> int:
        return int(math.ceil(self.task.time_limit_s / self.sim.control_dt_s - 1e-9))


# --------------------------------------------------------------------------- loading
def _check_range(value: Any, meta: Mapping, path: str) -> None:
    choices = meta.get("choices") or ()
    if choices and value not in choices:
        raise ConfigError(f"{path} = {value!r} is not allowed; choose one of {list(choices)}")
    lo, hi = meta.get("range", (None, None))
    items = value if isinstance(value, tuple) else (value,)
    for v in items:
        if isinstance(v, (int, float)) and not isinstance(v, bool):
            if not math.isfinite(v) or (lo is not None and v < lo) or (hi is not None and v > hi):
                raise ConfigError(f"{path} = {value!r} is out of range; allowed [{lo}, {hi}]")


def _coerce(value: Any, tp: Any, meta: Mapping, path: str) -> Any:
    origin = get_origin(tp)
    if dataclasses.is_dataclass(tp):
        if isinstance(value, tp):
            return value
        if not isinstance(value, Mapping):
            raise ConfigError(f"{path} must be a mapping, got {value!r}")
        return _build(tp, value, path)
    if origin is tuple:
        (item_tp, *_rest) = get_args(tp)
        if not isinstance(value, (list, tuple)):
            raise ConfigError(f"{path} must be a list, got {value!r}")
        return tuple(_coerce(v, item_tp, {}, f"{path}[{i}]") for i, v in enumerate(value))
    if tp is bool:
        if not isinstance(value, bool):
            raise ConfigError(f"{path} must be true or false, got {value!r}")
        return value
    if tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ConfigError(f"{path} must be an integer, got {value!r}")
        return value
    if tp is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ConfigError(f"{path} must be a number, got {value!r}")
        return float(value)
    if tp is str:
        if not isinstance(value, str):
            raise ConfigError(f"{path} must be a string, got {value!r}")
        return value
    raise ConfigError(f"{path}: unsupported type {tp}")  # pragma: no cover


def _build(cls: type, data: Mapping, path: str, base: Any = None) -> Any:
    """Build dataclass `cls` from `data`, starting from `base` (or the defaults)."""
    hints = get_type_hints(cls)
    fields = {f.name: f for f in dataclasses.fields(cls)}
    unknown = sorted(set(data) - set(fields))
    if unknown:
        where = path or "config"
        raise ConfigError(f"unknown key(s) {unknown} in {where}; known keys: {sorted(fields)}")
    base = base if base is not None else cls()
    values = {}
    for name, f in fields.items():
        key_path = f"{path}.{name}" if path else name
        current = getattr(base, name)
        if name not in data:
            values[name] = current
            continue
        raw = data[name]
        tp = hints[name]
        if dataclasses.is_dataclass(tp) and isinstance(raw, Mapping):
            values[name] = _build(tp, raw, key_path, base=current)
        elif get_origin(tp) is tuple and dataclasses.is_dataclass(get_args(tp)[0]):
            values[name] = _build_list(get_args(tp)[0], raw, current, key_path)
        else:
            values[name] = _coerce(raw, tp, f.metadata, key_path)
        _check_range(values[name], f.metadata, key_path)
    obj = cls(**values)
    _validate(obj, path)
    return obj


def _build_list(item_cls: type, raw: Any, current: tuple, path: str) -> tuple:
    """A list of dataclasses replaces the current list; entry i is built on top of the
    current item i (or the defaults where there is none)."""
    if not isinstance(raw, (list, tuple)):
        raise ConfigError(f"{path} must be a list, got {raw!r}")
    items = []
    for i, entry in enumerate(raw):
        base = current[i] if i < len(current) else None
        if not isinstance(entry, Mapping):
            raise ConfigError(f"{path}[{i}] must be a mapping, got {entry!r}")
        items.append(_build(item_cls, entry, f"{path}[{i}]", base=base))
    return tuple(items)


def _validate(obj: Any, path: str) -> None:
    """Cross-field checks."""
    p = (path + ".") if path else ""
    if isinstance(obj, SimConfig):
        ratio = obj.control_dt_s / obj.physics_dt_s
        if abs(ratio - round(ratio)) > 1e-6 or round(ratio) < 1:
            raise ConfigError(
                f"{p}control_dt_s = {obj.control_dt_s} must be a whole multiple of "
                f"{p}physics_dt_s = {obj.physics_dt_s} (ratio {ratio:.6g})")
    if isinstance(obj, JointConfig):
        if not obj.lower_limit_rad < obj.upper_limit_rad:
            raise ConfigError(f"{p}lower_limit_rad = {obj.lower_limit_rad} must be below "
                              f"upper_limit_rad = {obj.upper_limit_rad}")
        if obj.torque_gain_m3 <= 0:
            raise ConfigError(f"{p}muscle_a_m2 = {obj.muscle_a_m2} must exceed muscle_b_m2 * "
                              f"rest_contraction = {obj.muscle_b_m2 * obj.rest_contraction}")
    if isinstance(obj, ArmConfig):
        if obj.n_joints != 3:
            raise ConfigError(f"{p}joints has {obj.n_joints} entries; the SoftArm has 3")
    if isinstance(obj, ArimotoConfig):
        for name in ("kp_nm_per_rad", "kd_nms_per_rad"):
            if len(getattr(obj, name)) != 3:
                raise ConfigError(f"{p}{name} = {getattr(obj, name)} needs 3 values (one per joint)")
    if isinstance(obj, CameraConfig):
        for name in ("position_m", "look_at_m", "up"):
            if len(getattr(obj, name)) != 3:
                raise ConfigError(f"{p}{name} = {getattr(obj, name)} needs 3 values (x, y, z)")
        if not obj.near_m < obj.max_range_m <= obj.far_m:
            raise ConfigError(f"{p}: need near_m < max_range_m <= far_m, got {obj.near_m}, "
                              f"{obj.max_range_m}, {obj.far_m}")
        if obj.width_px * obj.height_px > 65535:
            raise ConfigError(f"{p}: {obj.width_px}x{obj.height_px} has more than 65535 pixels")
    if isinstance(obj, PerceptionConfig):
        if len(obj.grid_resolution_rad) != 3:
            raise ConfigError(f"{p}grid_resolution_rad = {obj.grid_resolution_rad} needs 3 values")
        if obj.enabled and not obj.cameras:
            raise ConfigError(f"{p}cameras is empty; give at least one camera or set enabled: false")
    if isinstance(obj, PeopleConfig):
        names = [b.name for b in obj.body_parts]
        if sorted(names) != sorted(BODY_PART_NAMES):
            raise ConfigError(f"{p}body_parts names {names} must be exactly {list(BODY_PART_NAMES)}")
    if isinstance(obj, BodyPartConfig) and len(obj.half_extents_m) != 3:
        raise ConfigError(f"{p}half_extents_m = {obj.half_extents_m} needs 3 values")
    if isinstance(obj, TaskConfig):
        for name in ("start_rad", "target_rad"):
            if len(getattr(obj, name)) not in (0, 3):
                raise ConfigError(f"{p}{name} = {getattr(obj, name)} needs 3 values or none")
    if isinstance(obj, StiffnessConfig) and obj.min_fraction > obj.max_fraction:
        raise ConfigError(f"{p}min_fraction = {obj.min_fraction} exceeds max_fraction = {obj.max_fraction}")
    if isinstance(obj, RenderConfig) and len(obj.camera_target_m) != 3:
        raise ConfigError(f"{p}camera_target_m = {obj.camera_target_m} needs 3 values (x, y, z)")


ConfigSource = Union[None, str, os.PathLike, Mapping[str, Any], EnvConfig]


def load_config(source: ConfigSource = None, overrides: Mapping[str, Any] | None = None) -> EnvConfig:
    """EnvConfig from defaults (None), a YAML file path, a nested dict, or an EnvConfig.

    `overrides` (a nested dict) is applied on top.
    """
    if source is None:
        cfg = EnvConfig()
    elif isinstance(source, EnvConfig):
        cfg = source
    elif isinstance(source, Mapping):
        cfg = _build(EnvConfig, source, "")
    elif isinstance(source, (str, os.PathLike)):
        path = os.fspath(source)
        if not os.path.isfile(path):
            raise ConfigError(f"config file {path!r} does not exist")
        with open(path, encoding="utf-8") as fh:
            try:
                data = yaml.safe_load(fh) or {}
            except yaml.YAMLError as exc:
                raise ConfigError(f"config file {path!r} is not valid YAML: {exc}") from exc
        if not isinstance(data, Mapping):
            raise ConfigError(f"config file {path!r} must hold a mapping at top level")
        cfg = _build(EnvConfig, data, "")
    else:
        raise ConfigError(f"config must be None, a path, a dict or an EnvConfig, got {type(source)}")
    if overrides:
        cfg = _build(EnvConfig, overrides, "", base=cfg)
    return cfg


def config_to_dict(cfg: Any) -> Any:
    """Plain nested dict/list form of a config (for YAML dumps and hashing)."""
    if dataclasses.is_dataclass(cfg):
        return {f.name: config_to_dict(getattr(cfg, f.name)) for f in dataclasses.fields(cfg)}
    if isinstance(cfg, tuple):
        return [config_to_dict(v) for v in cfg]
    return cfg


def default_yaml() -> str:
    """The defaults as YAML; `python -m softarm_env.config > configs/default.yaml`."""
    header = ("# Default configuration of SoftArmHRC-v0. Keys match softarm_env/config.py (units in the names).\n"
              "# Generated by `python -m softarm_env.config`; a test checks it equals the dataclass defaults.\n"
              "# Joint numbers are plausible values for the UNIPI SoftArm, not measurements: see README.\n"
              "# Body-part force limits and spring constants: ISO/TS 15066 figures from secondary sources, TO VERIFY.\n")
    return header + yaml.safe_dump(config_to_dict(EnvConfig()), sort_keys=False)


if __name__ == "__main__":
    print(default_yaml(), end="")
