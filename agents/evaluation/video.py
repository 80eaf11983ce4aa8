"""Record an episode of a policy, alone or beside another policy on the same episode, as a
GIF, an MP4 or a PNG strip, with the whole person and the whole arm in view.

    python -m agents.video --policy escape --beside baseline --scenario reach_and_retreat --seed 0 --out results/x.gif
    python -m agents.video --policy models/ppo_residual.zip --scenario random --seed 3 --out results/ppo.gif
    python -m agents.video --policy baseline --scenario static_hand --out docs/figures/strip.png

Policies as in `agents.suite`. `--beside B` runs B on the same scenario and seed (the same
person motion, start and target) and shows the two side by side. Each panel has a title
(the policy, its outcome: success or how it ended, the time, the impulse and the peak
force at the episode's end), the picture, and below it a time plot up to the present: the
peak contact force (N, left axis, the same scale in both panels) and the three joints'
stiffness fractions (right axis), with a cursor. `--no-plot` leaves the plot out (and,
for a single policy, the title: the bare frames).

Framing (`--camera fit`, the default): the episodes run first, recording the arm's joint
angles and the people's part poses at every kept frame; then one camera for all panels is
fitted and the frames are rendered from the recorded poses. The camera keeps the config's
`render:` pitch, field of view and size; its yaw puts it at right angles to the line from
the arm's base to the people (so neither hides the other; `--yaw` fixes it), and its target
and distance are those of the nearest camera whose picture holds, inside a margin, bounding
spheres of the arm at every kept frame, of the fixed bodies and of every person's parts at
every kept frame, except a person with no part within FRAME_RADIUS_M of the arm's base (a
person walking in or away). Each frame is checked against the camera and the command warns of any
frame with a framed part out of view. `--camera config` uses the config's `render:` camera.

Every `--every`-th control step is kept (default 4: 25 frames/s at 100 Hz control), plus the
last. An existing file is not overwritten unless --overwrite is given. MP4 needs
imageio-ffmpeg; an --out ending in .png writes a strip of 4 frames spread over the episode
(across for one policy, down for two).
"""

from __future__ import annotations

import argparse
import math
import sys
from dataclasses import dataclass, field
from pathlib import Path

import gymnasium as gym
import numpy as np

import softarm_env  # noqa: F401
from agents.policies.loading import load_policy
from softarm_env.config import ConfigError, RenderConfig, config_to_dict, load_config
from softarm_env.world.generator import load_scenario
from softarm_env.world.people import part_extent_m

from .episodes import run_episode

STRIP_FRAMES = 4  # frames in a .png strip
FRAME_RADIUS_M = 1.5  # people farther than this (horizontally, nearest part) from the arm's base are not framed
MARGIN = 0.06  # fraction of the picture's half-size kept free around the framed scene
PLOT_FRACTION = 0.5  # plot height / picture height
STIFFNESS_COLOURS = ("tab:blue", "tab:green", "tab:purple")


# ---------------------------------------------------------------------------- framing
def camera_axes(yaw_deg: float, pitch_deg: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Right, up and forward unit vectors (3,) of pybullet's orbit camera (z up)."""
    y, p = math.radians(yaw_deg), math.radians(pitch_deg)
    right = np.array([math.cos(y), math.sin(y), 0.0])
    forward = np.array([-math.cos(p) * math.sin(y), math.cos(p) * math.cos(y), math.sin(p)])
    return right, np.cross(right, forward), forward


def arm_spheres(kin, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Spheres (centres (N, 3) m, radii (N,) m) holding the whole arm, column included, at
    each of the configurations q (K, 3)."""
    q = np.atleast_2d(q)
    p = kin.points(q)
    centres, radii = [], []
    for s in np.linspace(0.0, 1.0, 9):  # 1/8 of a link apart: the link's radius plus 1/16 of it covers between
        centres += [p["shoulder"] + s * (p["elbow"] - p["shoulder"]), p["elbow"] + s * (p["tip"] - p["elbow"])]
        radii += [
            np.full(len(q), kin.radius_m[2] + kin.upper_arm_m / 16),
            np.full(len(q), kin.radius_m[3] + kin.forearm_m / 16),
        ]
    column = np.linspace(0.0, 1.0, 7)[:, None] * np.array([0.0, 0.0, kin.base_height_m])
    centres.append(column)
    radii.append(np.full(7, max(kin.radius_m[0], kin.radius_m[1]) + kin.base_height_m / 12))
    return np.concatenate(centres), np.concatenate(radii)


def framed_people(positions_m: np.ndarray, extents_m: np.ndarray, person: np.ndarray) -> np.ndarray:
    """Which parts (P,) of the people at one instant to frame (positions (P, 3), extents
    (P,), m; person (P,): whose part it is): every part of each person with a part
    reaching within FRAME_RADIUS_M of the arm's base, horizontally."""
    near = np.hypot(positions_m[:, 0], positions_m[:, 1]) - extents_m <= FRAME_RADIUS_M
    return np.isin(person, person[near])


def fit_camera(
    rc: RenderConfig, centres: np.ndarray, radii: np.ndarray, yaw_deg: float, margin: float = MARGIN
) -> RenderConfig:
    """`rc` with the orbit target and distance of the nearest camera at (yaw_deg, rc's pitch)
    whose picture holds every sphere (centres (N, 3), radii (N,)) inside `margin` of its
    half-size. The camera's position e must satisfy (c - e) . n + r |n| <= 0 for each side
    plane's normal n: linear in e, so each pair of opposite sides fixes e's sideways (or
    upward) coordinate and bounds its forward one; the camera takes the farther bound."""
    right, up, forward = camera_axes(yaw_deg, rc.camera_pitch_deg)
    tv = (1.0 - margin) * math.tan(math.radians(rc.vertical_fov_deg) / 2)
    th = tv * rc.width_px / rc.height_px
    m = []
    for n in (right - th * forward, -right - th * forward, up - tv * forward, -up - tv * forward):
        m.append(float(np.max(centres @ n + radii * np.linalg.norm(n))))
    a, b = 0.5 * (m[0] - m[1]), 0.5 * (m[2] - m[3])
    c = min(-(m[0] + m[1]) / (2 * th), -(m[2] + m[3]) / (2 * tv))
    eye = a * right + b * up + c * forward
    depth = float(np.clip(np.median((centres - eye) @ forward), 0.5, 19.0))
    target = eye + depth * forward
    return RenderConfig(
        **{
            **rc.model_dump(),
            "camera_target_m": tuple(float(x) for x in target),
            "camera_distance_m": depth,
            "camera_yaw_deg": float(yaw_deg),
        }
    )


def auto_yaw(rc: RenderConfig, people_centres: np.ndarray) -> float:
    """A yaw putting the camera at right angles to the line from the arm's base to the
    people's centre (of the two, the one nearer the configured camera); rc's yaw without people."""
    if len(people_centres) == 0:
        return rc.camera_yaw_deg
    x, y = people_centres[:, :2].mean(axis=0)
    towards = math.degrees(math.atan2(y, x))
    # the camera's azimuth from its target is yaw - 90 deg (pybullet's orbit camera)
    options = [towards + 90.0, towards - 90.0]
    configured = rc.camera_yaw_deg - 90.0
    best = min(options, key=lambda a: abs((a - configured + 180.0) % 360.0 - 180.0))
    return (best + 90.0 + 180.0) % 360.0 - 180.0


def scene_camera(panels: list[Panel], rc: RenderConfig, kin, yaw_deg: float | None = None) -> RenderConfig:
    """One fitted camera for the recorded episodes of `panels`: it holds the arm at every
    kept frame, the fixed bodies, and the people's parts at every kept frame (those within
    FRAME_RADIUS_M of the arm's base)."""
    people_c = [p.part_pos[k][p.part_near[k]] for p in panels for k in range(len(p.q))]
    people_r = [p.part_extent[p.part_near[k]] for p in panels for k in range(len(p.q))]
    pc = np.concatenate(people_c + [p.fixed_centres for p in panels])
    pr = np.concatenate(people_r + [p.fixed_radii for p in panels])
    ac, ar = arm_spheres(kin, np.concatenate([np.asarray(p.q) for p in panels]))
    yaw = auto_yaw(rc, np.concatenate(people_c)) if yaw_deg is None else yaw_deg
    return fit_camera(rc, np.concatenate([ac, pc]), np.concatenate([ar, pr]), yaw)


def in_view(centres: np.ndarray, radii: np.ndarray, rc: RenderConfig) -> np.ndarray:
    """Whether each sphere (centres (N, 3), radii (N,)) lies inside the picture of camera `rc`."""
    right, up, forward = camera_axes(rc.camera_yaw_deg, rc.camera_pitch_deg)
    rel = centres - (np.asarray(rc.camera_target_m) - rc.camera_distance_m * forward)
    depth = rel @ forward
    tv = math.tan(math.radians(rc.vertical_fov_deg) / 2)
    th = tv * rc.width_px / rc.height_px
    # distances to the side planes, as fit_camera's constraints
    ok = depth - radii >= rc.near_m
    for axis, t in ((right, th), (up, tv)):
        for sign in (1.0, -1.0):
            n = sign * axis - t * forward
            ok &= rel @ n + radii * np.linalg.norm(n) <= 1e-9
    return ok


# ---------------------------------------------------------------------------- one episode
@dataclass
class Panel:
    """One policy's recorded episode: per control step (the reset's first) the time (s),
    the peak contact force (N) and the stiffness fractions (3,); per kept frame the step,
    the arm's q (3,) and the people's part poses; then the rendered frames."""

    name: str
    time_s: list[float] = field(default_factory=list)
    force_n: list[float] = field(default_factory=list)
    stiffness: list[np.ndarray] = field(default_factory=list)
    frame_steps: list[int] = field(default_factory=list)
    q: list[np.ndarray] = field(default_factory=list)
    part_pos: list[np.ndarray] = field(default_factory=list)  # (P, 3) per kept frame
    part_quat: list[np.ndarray] = field(default_factory=list)  # (P, 4) per kept frame
    part_near: list[np.ndarray] = field(default_factory=list)  # (P,) framed parts per kept frame
    part_extent: np.ndarray = field(default_factory=lambda: np.empty(0))  # (P,) bounding radii (m)
    part_person: np.ndarray = field(default_factory=lambda: np.empty(0, dtype=int))  # (P,) whose part
    fixed_centres: np.ndarray = field(default_factory=lambda: np.empty((0, 3)))
    fixed_radii: np.ndarray = field(default_factory=lambda: np.empty(0))
    row: dict = field(default_factory=dict)
    frames: dict[int, np.ndarray] = field(default_factory=dict)  # kept frame index -> picture (those rendered)
    camera: RenderConfig | None = None  # the fitted camera (None: the config's)
    out_of_view: int = 0  # frames with a framed part of the people or the arm outside the picture

    def title(self) -> str:
        r = self.row
        how = "success" if r["success"] else str(r["end"]).replace("_", " ")
        return f"{self.name}: {how} at {r['time_s']:.2f} s, {r['impulse_ns']:.2f} N·s, peak {r['peak_force_n']:.0f} N"


def run_panel(name: str, policy, env: gym.Env, seed: int, every: int) -> Panel:
    """run_episode of `policy` on `env` from reset(seed), recording the plot's series at
    every step and the scene's state at every `every`-th step and the last (to render later)."""
    panel = Panel(name)
    u = env.unwrapped
    client = u.sim.client

    def keep(env_: gym.Env, obs, info: dict) -> None:
        step = u.elapsed_steps
        if step == 0:
            panel.part_extent = np.array([part_extent_m(p.part) for p in u.people.parts])
            panel.part_person = np.array([p.person for p in u.people.parts], dtype=int)
            fixed = u.people.scenario.fixed_bodies
            panel.fixed_centres = np.array([f.position_m for f in fixed], dtype=float).reshape(-1, 3)
            panel.fixed_radii = np.array([float(np.linalg.norm(f.half_extents_m)) for f in fixed])
        panel.time_s.append(step * u.control_dt_s)  # control steps; a decision may hold several
        panel.force_n.append(float(info.get("peak_contact_force_n", 0.0)))
        panel.stiffness.append(np.array(u.robot.stiffness_fraction, dtype=float))
        if (len(panel.time_s) - 1) % every == 0 or "episode_impact" in info:  # the reset's, every n-th decision's, the end
            poses = [client.getBasePositionAndOrientation(p.body_id) for p in u.people.parts]
            pos = np.array([p for p, _ in poses], dtype=float).reshape(-1, 3)
            panel.frame_steps.append(step)
            panel.q.append(np.array(u.robot.q, dtype=float))
            panel.part_pos.append(pos)
            panel.part_quat.append(np.array([q for _, q in poses], dtype=float).reshape(-1, 4))
            panel.part_near.append(framed_people(pos, panel.part_extent, panel.part_person))

    panel.row = run_episode(policy, env, seed, keep)
    return panel


def render_panel(panel: Panel, env: gym.Env, rc: RenderConfig | None, which=None) -> None:
    """Render the panel's kept frames (`which`: their indices; default all) from camera `rc`
    (None: the env's configured one), posing the arm and the people as recorded (the env
    is left posed so). Counts the frames where a framed part is out of the picture."""
    u = env.unwrapped
    bodies = [p.body_id for p in u.people.parts]
    kin = u.robot.kinematics
    for k in range(len(panel.q)) if which is None else sorted(set(which)):
        q = panel.q[k]
        u.robot.body.reset(q)
        for body, pos, quat in zip(bodies, panel.part_pos[k], panel.part_quat[k]):
            u.sim.set_base_pose(body, pos.tolist(), quat.tolist())
        panel.frames[k] = u.sim.render_orbit(rc) if rc is not None else env.render()
        if rc is not None:
            ac, ar = arm_spheres(kin, q[None])
            near = panel.part_near[k]
            c = np.concatenate([ac, panel.part_pos[k][near]])
            r = np.concatenate([ar, panel.part_extent[near]])
            panel.out_of_view += int(not in_view(c, r, rc).all())


# ---------------------------------------------------------------------------- pictures
def _figure(width_px: int, height_px: int):
    """A matplotlib figure of width_px x height_px pixels on an Agg canvas (no pyplot)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width_px / 100, height_px / 100), dpi=100)
    FigureCanvasAgg(fig)
    return fig


def _canvas_rgb(fig) -> np.ndarray:
    fig.canvas.draw()
    return np.asarray(fig.canvas.buffer_rgba())[..., :3].copy()


def title_image(text: str, width_px: int) -> np.ndarray:
    """A white band (H, width_px, 3) uint8 with `text`, shrunk to fit the width."""
    size = max(6.0, min(12.0, width_px / 36))
    fig = _figure(width_px, int(round(size * 2.2)))
    t = fig.text(0.5, 0.5, text, ha="center", va="center", fontsize=size)
    fig.canvas.draw()
    width = t.get_window_extent().width
    if width > 0.98 * width_px:
        t.set_fontsize(size * 0.98 * width_px / width)
    return _canvas_rgb(fig)


class TimePlot:
    """The plot under a panel: peak contact force (N) and stiffness fractions up to a time,
    with a cursor; redrawn per frame into an RGB array (Agg)."""

    def __init__(self, panel: Panel, width_px: int, height_px: int, t_max_s: float, force_max_n: float) -> None:
        self.panel = panel
        self.fig = _figure(width_px, height_px)
        size = max(5.0, min(9.0, width_px / 50))
        ax = self.fig.add_axes((0.11, 0.22, 0.76, 0.62))
        ax2 = ax.twinx()
        self.t = np.asarray(panel.time_s)
        self.f = np.asarray(panel.force_n)
        self.k = np.asarray(panel.stiffness)
        (self.force_line,) = ax.plot([], [], color="tab:red", lw=1.2, label="peak force")
        self.stiff_lines = [
            ax2.plot([], [], color=c, lw=1.0, label=f"stiffness j{j + 1}")[0] for j, c in enumerate(STIFFNESS_COLOURS)
        ]
        self.cursor = ax.axvline(0.0, color="0.3", lw=0.8, ls="--")
        self.clock = ax.text(0.99, 0.95, "", transform=ax.transAxes, ha="right", va="top", fontsize=size)
        ax.set_xlim(0.0, t_max_s)
        ax.set_ylim(0.0, force_max_n)
        ax2.set_ylim(0.0, 1.05)
        ax.set_xlabel("time (s)", fontsize=size, labelpad=1)
        ax.set_ylabel("force (N)", fontsize=size, color="tab:red", labelpad=1)
        ax2.set_ylabel("stiffness", fontsize=size, labelpad=1)
        for a in (ax, ax2):
            a.tick_params(labelsize=size * 0.9, pad=1, length=2)
        ax.legend(
            handles=[self.force_line, *self.stiff_lines],
            labels=["peak contact force", "stiffness j1", "j2", "j3"],
            fontsize=size * 0.85,
            ncol=4,
            loc="lower left",
            bbox_to_anchor=(0.0, 1.0),
            frameon=False,
            borderaxespad=0.1,
            handlelength=1.2,
            columnspacing=0.8,
        )

    def image(self, step: int) -> np.ndarray:
        """The plot up to control step `step` (clipped to the episode's end)."""
        n = min(step, len(self.t) - 1) + 1
        self.force_line.set_data(self.t[:n], self.f[:n])
        for j, line in enumerate(self.stiff_lines):
            line.set_data(self.t[:n], self.k[:n, j])
        self.cursor.set_xdata([self.t[n - 1]] * 2)
        self.clock.set_text(f"t = {self.t[n - 1]:.2f} s")
        return _canvas_rgb(self.fig)


def frame_count(panels: list[Panel]) -> int:
    """Frames of the video: the longest episode's kept frames."""
    return max(len(p.q) for p in panels)


def strip_indices(n: int) -> np.ndarray:
    """The STRIP_FRAMES frames of a .png strip, spread over n frames."""
    return np.linspace(0, n - 1, STRIP_FRAMES).round().astype(int)


def compose(panels: list[Panel], plot: bool, titles: bool, indices=None) -> list[np.ndarray]:
    """The video's frames `indices` (default all): each policy's panel (title, picture,
    plot) side by side; a panel whose episode ended first holds its last frame."""
    height, width = next(iter(panels[0].frames.values())).shape[:2]
    n = frame_count(panels)
    t_max = max(p.time_s[-1] for p in panels)
    force_max = max(5.0, 1.1 * max(max(p.force_n) for p in panels))
    heads = [title_image(p.title(), width) for p in panels] if titles else None
    plots = [TimePlot(p, width, max(60, int(round(PLOT_FRACTION * height))), t_max, force_max) for p in panels]
    out = []
    for i in range(n) if indices is None else indices:
        columns = []
        for k, p in enumerate(panels):
            j = min(i, len(p.q) - 1)
            parts = ([heads[k]] if heads else []) + [p.frames[j]]
            if plot:  # the cursor at this frame's time (a finished panel stays at its end)
                parts.append(plots[k].image(p.frame_steps[j]))
            columns.append(np.concatenate(parts, axis=0))
        out.append(np.concatenate(columns, axis=1))
    return out


# ---------------------------------------------------------------------------- the command
def record(
    policy_spec: str,
    out: Path,
    scenario: str = "random",
    seed: int = 0,
    every: int = 4,
    env_config: str | None = None,
    seconds: float = 8.0,
    beside: str | None = None,
    plot: bool | None = None,
    camera: str = "fit",
    yaw_deg: float | None = None,
    size: tuple[int, int] | None = None,
) -> int:
    """Write the episode to `out`; returns the number of frames. `beside`: a second policy
    on the same episode, side by side; `plot` (default: on with `beside`): titles and time
    plots under the pictures (off, one policy: the bare frames); `camera` "fit" (framed from
    the scene) or "config"; `yaw_deg`: the fitted camera's yaw (default: across the
    arm-to-people line); `size`: (width, height) px of a picture (default: config render)."""
    strip = out.suffix.lower() == ".png"
    panels = record_panels(policy_spec, scenario, seed, every, env_config, seconds, beside, camera, yaw_deg, size, strip)
    return write(panels, out, every, beside is not None if plot is None else plot)


def record_panels(
    policy_spec: str,
    scenario: str = "random",
    seed: int = 0,
    every: int = 4,
    env_config: str | None = None,
    seconds: float = 8.0,
    beside: str | None = None,
    camera: str = "fit",
    yaw_deg: float | None = None,
    size: tuple[int, int] | None = None,
    strip: bool = False,
) -> list[Panel]:
    """The episode of `policy_spec` (and of `beside`, on the same scenario and seed), one
    Panel each, seen by one camera (see `record`); `strip`: render only a strip's frames."""
    if camera not in ("fit", "config"):
        raise ValueError(f"camera {camera!r} is not 'fit' or 'config'")
    if every < 1:
        raise ValueError(f"every {every}: must be 1 or more")
    extra: dict = {"people": {"scenario": scenario}, "task": {"time_limit_s": seconds}}
    if size is not None:
        extra["render"] = {"width_px": int(size[0]), "height_px": int(size[1])}
    env_cfg = load_config(load_config(env_config), extra)
    specs = [policy_spec] + ([beside] if beside is not None else [])
    loaded = [load_policy(spec, env_cfg) for spec in specs]
    envs = [gym.make("SoftArmHRC-v0", render_mode="rgb_array", config=config_to_dict(cfg)) for _, cfg in loaded]
    try:
        panels = [run_panel(spec, policy, env, seed, every) for spec, (policy, _), env in zip(specs, loaded, envs)]
        u = envs[0].unwrapped
        rc = scene_camera(panels, u.config.render, u.robot.kinematics, yaw_deg) if camera == "fit" else None
        n = frame_count(panels)
        for panel, env in zip(panels, envs):
            panel.camera = rc
            which = [min(i, len(panel.q) - 1) for i in strip_indices(n)] if strip else None
            render_panel(panel, env, rc, which)
        return panels
    finally:
        for env in envs:
            env.close()


def write(panels: list[Panel], out: Path, every: int, plot: bool) -> int:
    """Write the panels' video (.gif, .mp4) or strip (.png) to `out`; returns the frame count."""
    import imageio.v2 as imageio

    strip = out.suffix.lower() == ".png"
    indices = strip_indices(frame_count(panels)) if strip else range(frame_count(panels))
    if plot or len(panels) > 1:
        frames = compose(panels, plot, titles=True, indices=indices)
    else:
        frames = [panels[0].frames[i] for i in indices]
    dt = panels[0].time_s[1] - panels[0].time_s[0] if len(panels[0].time_s) > 1 else 0.01
    fps = max(1, round(1.0 / (dt * every)))
    out.parent.mkdir(parents=True, exist_ok=True)
    if strip:  # STRIP_FRAMES frames spread over the episode: across, or down for two policies
        imageio.imwrite(out, np.concatenate(frames, axis=0 if len(panels) > 1 else 1))
        return STRIP_FRAMES
    if out.suffix.lower() == ".gif":
        imageio.mimsave(out, frames, duration=1.0 / fps, loop=0)
    else:
        imageio.mimsave(out, frames, fps=fps)
    return len(frames)


def _size(text: str) -> tuple[int, int]:
    try:
        w, h = (int(x) for x in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: write WIDTHxHEIGHT, e.g. 480x360") from None
    if not (16 <= w <= 4096 and 16 <= h <= 4096):
        raise argparse.ArgumentTypeError(f"{text!r}: width and height must be in [16, 4096]")
    return w, h


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--policy", default="baseline")
    parser.add_argument("--beside", default=None, help="a second policy on the same episode, side by side")
    parser.add_argument("--scenario", default="random")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--every", type=int, default=4)
    parser.add_argument("--seconds", type=float, default=8.0, help="episode length (s)")
    parser.add_argument("--env-config", default=None)
    parser.add_argument("--camera", choices=("fit", "config"), default="fit")
    parser.add_argument("--yaw", type=float, default=None, help="the fitted camera's yaw (deg)")
    parser.add_argument("--size", type=_size, default=None, help="picture size WIDTHxHEIGHT (default: config render)")
    parser.add_argument("--no-plot", action="store_true", help="no titles or plots (one policy: the bare frames)")
    parser.add_argument("--out", type=Path, default=Path("results") / "episode.gif")
    parser.add_argument("--overwrite", action="store_true")
    args = parser.parse_args(argv)
    if args.every < 1:
        raise SystemExit(f"--every {args.every}: must be 1 or more (keep every n-th frame)")
    if not 0.01 <= args.seconds <= 600:
        raise SystemExit(f"--seconds {args.seconds}: must be in [0.01, 600]")
    if args.out.suffix.lower() not in (".gif", ".mp4", ".png"):
        raise SystemExit(f"--out {str(args.out)!r}: must end in .gif, .mp4 or .png (a strip of frames)")
    if args.out.is_dir():
        raise SystemExit(f"--out {str(args.out)!r} is a folder; give a .gif, .mp4 or .png file name")
    if args.out.exists() and not args.overwrite:
        raise SystemExit(f"refusing to overwrite {args.out}; pass --overwrite")
    env_config = args.env_config
    if env_config is None and args.policy.endswith(".zip") and Path(args.policy).with_suffix(".yaml").is_file():
        env_config = str(Path(args.policy).with_suffix(".yaml"))
    try:
        cfg = load_config(env_config)
        load_scenario(args.scenario, cfg.people.scenarios_file, cfg.people.random)
    except ConfigError as exc:
        raise SystemExit(f"--scenario {args.scenario!r}: {exc}") from None
    for spec in [args.policy] + ([args.beside] if args.beside else []):
        load_policy(spec, cfg)  # a bad spec exits here, naming it, before any episode
    strip = args.out.suffix.lower() == ".png"
    panels = record_panels(
        args.policy,
        args.scenario,
        args.seed,
        args.every,
        env_config,
        args.seconds,
        beside=args.beside,
        camera=args.camera,
        yaw_deg=args.yaw,
        size=args.size,
        strip=strip,
    )
    n = write(panels, args.out, args.every, plot=not args.no_plot)
    for p in panels:
        print(f"{p.title()} ({args.scenario}, seed {args.seed})")
        if p.out_of_view:
            print(f"  warning: {p.out_of_view} of {len(p.frames)} frames have a part of the arm or a person out of view")
    print(f"wrote {args.out} ({n} frames)\nreproduce: python -m agents.video {' '.join(sys.argv[1:])}")


if __name__ == "__main__":
    main()
