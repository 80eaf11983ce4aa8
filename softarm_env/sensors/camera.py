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
from .analytic import CAPSULE, CYLINDER, AnalyticRenderer, scene_arrays
from .kernels import metric_depth, noisy_depth, segment_masks

RENDERERS = ("analytic", "tiny_renderer")
# how the analytic renderer draws the arm's primitives (the URDF's: a cylinder column)
_ARM_KINDS = np.array([CYLINDER if name == "column" else CAPSULE for name in CAPSULE_NAMES], dtype=np.int64)
_NO_ARM = (np.empty(0, dtype=np.int64), -1, np.empty((0, 3)), np.empty((0, 3)), np.empty(0))


def dropout_pixels(rng: np.random.Generator, n_pixels: int, probability: float) -> np.ndarray:
    """Flat indices (sorted) of the pixels that drop out, each of n_pixels independently
    with `probability`: the gaps between dropped pixels of a Bernoulli sequence are geometric,
    so about n_pixels * probability draws are made instead of n_pixels."""
    if not 0.0 <= probability <= 1.0:
        raise ValueError(f"dropout probability {probability} is not in [0, 1]")
    if probability == 0.0 or n_pixels == 0:
        return np.empty(0, dtype=np.int64)
    expected = n_pixels * probability
    gaps = [rng.geometric(probability, size=int(expected + 6.0 * np.sqrt(expected) + 8))]
    while gaps[-1].size and int(sum(g.sum() for g in gaps)) < n_pixels:  # rarely: more gaps
        gaps.append(rng.geometric(probability, size=gaps[0].size))
    index = np.cumsum(np.concatenate(gaps)) - 1
    return index[index < n_pixels]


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
        arm (body arm_id) at arm_q_rad if both are given, then the sim's static primitive
        bodies (and the floor)."""
        scene = self.sim.primitive_scene()
        if arm_id >= 0 and arm_q_rad is not None:
            if self.kinematics is None:
                raise ValueError(
                    "the analytic renderer needs the arm's kinematics to draw the arm (DepthCamera(kinematics=...))"
                )
            caps = self.kinematics.capsules(np.asarray(arm_q_rad, dtype=float))
            arm = (_ARM_KINDS, int(arm_id), caps.p0[0], caps.p1[0], caps.radius_m)
        else:
            arm = _NO_ARM
        return scene_arrays(*arm, scene.kinds, scene.bodies, scene.centres_m, scene.quaternions_xyzw, scene.dims_m)

    def add_noise(self, depth_m: np.ndarray) -> np.ndarray:
        """Seeded noise of standard deviation noise_std_base_m + noise_std_per_m2 depth^2, range
        limit (+inf), and dropout (NaN) pixels, each pixel independently with
        dropout_probability. A pixel's noise does not depend on what the others see (hiding
        the floor leaves the people's pixels as they were)."""
        cfg = self.cfg
        depth = np.asarray(depth_m, dtype=np.float64)
        normal = self.rng.standard_normal(depth.shape)
        uniform = np.ones(depth.shape)  # noisy_depth drops a pixel where uniform < dropout_probability
        uniform.flat[dropout_pixels(self.rng, depth.size, cfg.dropout_probability)] = 0.0
        return noisy_depth(
            depth,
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
