"""Simulated depth camera: renders the world, returns metric depth with noise, dropout, a
range limit and latency, and which pixels see a person or the arm.

Two renderers give the noise-free z-depth and the body id of each pixel's first surface:
"analytic" (sensors.analytic: exact rays against the scene's primitives, the arm's from
its kinematics at the frame's q and the static bodies from the sim's record of their
poses, no pybullet call) and "tiny_renderer" (pybullet's getCameraImage, which also draws
bodies the sim does not record, such as meshes).

A frame (`DepthFrame`) holds the noisy depth (m; +inf: no return within range; NaN: a
dropped-out pixel, which a real sensor flags as invalid) and two masks from the
segmentation, standing in for a background subtraction (person pixels) and a robot mask
from the arm's model (arm pixels). What each pixel tells about the space along its ray
(seen obstacle, seen free, unknown) is decided by `perception.visibility`.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from ..config import CameraConfig
from ..perception.camera_model import PinholeCamera
from ..robot.kinematics import CAPSULE_NAMES, ArmKinematics
from ..sim import PhysicsClient
from .analytic import CAPSULE, CYLINDER, AnalyticRenderer, frames_from_quaternions, segment_primitives
from .kernels import metric_depth, noisy_depth, segment_masks

RENDERERS = ("analytic", "tiny_renderer")
# how the analytic renderer draws the arm's primitives (the URDF's: a cylinder column)
_ARM_KINDS = np.array([CYLINDER if name == "column" else CAPSULE for name in CAPSULE_NAMES], dtype=np.int64)


def pinhole_from_config(cfg: CameraConfig) -> PinholeCamera:
    return PinholeCamera(
        tuple(cfg.position_m),
        tuple(cfg.look_at_m),
        tuple(cfg.up),
        cfg.vertical_fov_deg,
        cfg.width_px,
        cfg.height_px,
        cfg.near_m,
        cfg.far_m,
    )


@dataclass(frozen=True)
class DepthFrame:
    """One delivered frame; arrays (H, W)."""

    depth_m: np.ndarray  # noisy depth: +inf no return within range, NaN dropped out
    person: np.ndarray  # bool: the first surface is a person
    arm: np.ndarray  # bool: the first surface is the arm (column included)
    arm_q_rad: np.ndarray  # the arm's configuration when the frame was taken (3,)

    @property
    def obstacle_m(self) -> np.ndarray:
        """O_DM: the measured depth where a person is seen, +inf elsewhere."""
        return np.where(self.person & np.isfinite(self.depth_m), self.depth_m, np.inf)


class DepthCamera:
    """One fixed depth camera in a physics client.

    renderer "tiny_renderer" (pybullet's) or "analytic" (sensors.analytic, which draws
    the sim's static primitive bodies and, given `kinematics`, the arm at the q of each
    capture)."""

    def __init__(
        self,
        sim: PhysicsClient,
        cfg: CameraConfig,
        renderer: str = "tiny_renderer",
        kinematics: ArmKinematics | None = None,
    ) -> None:
        if renderer not in RENDERERS:
            raise ValueError(f"renderer {renderer!r} is not one of {RENDERERS}")
        self.sim = sim
        self.cfg = cfg
        self.renderer = renderer
        self.kinematics = kinematics
        self.model = pinhole_from_config(cfg)
        self.view = sim.view_matrix(cfg.position_m, cfg.look_at_m, cfg.up)
        self.projection = sim.projection_matrix(cfg.vertical_fov_deg, self.model.aspect, cfg.near_m, cfg.far_m)
        self._analytic = AnalyticRenderer(self.model, cfg.max_range_m)
        self.rng = np.random.default_rng(0)
        self._buffer: deque[DepthFrame] = deque(maxlen=cfg.latency_frames + 1)
        self._arm_key: tuple[int, bytes] | None = None
        self._arm_parts: tuple[np.ndarray, ...] = ()

    def reset(self, rng: np.random.Generator) -> None:
        self.rng = rng
        self._buffer.clear()

    def render(self, arm_id: int = -1, arm_q_rad: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Noise-free z-depth (H, W) in metres (+inf beyond range) and segmentation ids
        (H, W) (-1: nothing). The analytic renderer draws the arm (body arm_id) at
        arm_q_rad if both are given; TinyRenderer draws the arm where pybullet has it."""
        if self.renderer == "analytic":
            return self.render_analytic(arm_id, arm_q_rad)
        return self.render_tiny()

    def render_tiny(self) -> tuple[np.ndarray, np.ndarray]:
        """render() by pybullet's TinyRenderer."""
        cfg = self.cfg
        z, seg = self.sim.render_depth(cfg.width_px, cfg.height_px, self.view, self.projection)
        return metric_depth(z, cfg.far_m * cfg.near_m, cfg.far_m - cfg.near_m, cfg.far_m, cfg.max_range_m), seg

    def render_analytic(self, arm_id: int = -1, arm_q_rad: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """render() by exact ray casts of the sim's primitive scene (and the arm)."""
        return self._analytic.render(*self.scene_primitives(arm_id, arm_q_rad))

    def scene_primitives(self, arm_id: int = -1, arm_q_rad: np.ndarray | None = None) -> tuple[np.ndarray, ...]:
        """(kinds, bodies, centres, frames, dims) of what the analytic renderer draws: the
        sim's static primitive bodies (and floor) and, if given, the arm at arm_q_rad."""
        scene = self.sim.primitive_scene()
        parts = (scene.kinds, scene.bodies, scene.centres_m, frames_from_quaternions(scene.quaternions_xyzw), scene.dims_m)
        if arm_id < 0 or arm_q_rad is None:
            return parts
        arm = self._arm_primitives(int(arm_id), np.asarray(arm_q_rad, dtype=float))
        return tuple(np.concatenate([a, b]) for a, b in zip(arm, parts))

    def _arm_primitives(self, arm_id: int, q_rad: np.ndarray) -> tuple[np.ndarray, ...]:
        """(kinds, bodies, centres, frames, dims) of the arm's column, housing and links at q
        (the last q's kept: cameras capturing together ask for the same one)."""
        if self.kinematics is None:
            raise ValueError("the analytic renderer needs the arm's kinematics to draw the arm (DepthCamera(kinematics=...))")
        key = (arm_id, q_rad.tobytes())
        if key != self._arm_key:
            caps = self.kinematics.capsules(q_rad)
            centres, frames, half = segment_primitives(caps.p0[0], caps.p1[0])
            dims = np.zeros((len(half), 3))
            dims[:, 0], dims[:, 1] = caps.radius_m, half
            self._arm_parts = (_ARM_KINDS, np.full(len(half), arm_id, dtype=np.int64), centres, frames, dims)
            self._arm_key = key
        return self._arm_parts

    def add_noise(self, depth_m: np.ndarray) -> np.ndarray:
        """Seeded noise of standard deviation noise_std_base_m + noise_std_per_m2 depth^2, range
        limit (+inf), and dropout (NaN) pixels."""
        cfg = self.cfg
        normal = self.rng.standard_normal(depth_m.shape)
        uniform = self.rng.random(depth_m.shape)
        return noisy_depth(
            np.asarray(depth_m, dtype=np.float64),
            normal,
            uniform,
            cfg.noise_std_base_m,
            cfg.noise_std_per_m2,
            cfg.max_range_m,
            cfg.dropout_probability,
        )

    def capture(self, obstacle_ids: Iterable[int], arm_id: int, arm_q_rad: np.ndarray) -> DepthFrame:
        """Take a frame now (the arm at arm_q_rad); returns the frame delivered after the
        camera's latency (the oldest in the buffer)."""
        depth, seg = self.render(int(arm_id), arm_q_rad)
        person, arm = segment_masks(seg, np.fromiter(obstacle_ids, dtype=np.int64), int(arm_id))
        self._buffer.append(DepthFrame(self.add_noise(depth), person, arm, np.array(arm_q_rad, dtype=float)))
        return self._buffer[0]
