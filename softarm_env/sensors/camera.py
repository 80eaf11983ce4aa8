"""Simulated depth camera: renders the pybullet world, returns metric depth with noise,
dropout, a range limit and latency, and which pixels see a person or the arm.

A frame (`DepthFrame`) holds the noisy depth (m; +inf: no return within range; NaN: a
dropped-out pixel, which a real sensor flags as invalid) and two masks from pybullet's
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
from ..sim import PhysicsClient
from .kernels import metric_depth, noisy_depth, segment_masks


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
    """One fixed depth camera in a physics client."""

    def __init__(self, sim: PhysicsClient, cfg: CameraConfig) -> None:
        self.sim = sim
        self.cfg = cfg
        self.model = pinhole_from_config(cfg)
        self.view = sim.view_matrix(cfg.position_m, cfg.look_at_m, cfg.up)
        self.projection = sim.projection_matrix(cfg.vertical_fov_deg, self.model.aspect, cfg.near_m, cfg.far_m)
        self.rng = np.random.default_rng(0)
        self._buffer: deque[DepthFrame] = deque(maxlen=cfg.latency_frames + 1)

    def reset(self, rng: np.random.Generator) -> None:
        self.rng = rng
        self._buffer.clear()

    def render(self) -> tuple[np.ndarray, np.ndarray]:
        """Noise-free z-depth (H, W) in metres (+inf beyond range) and segmentation ids."""
        cfg = self.cfg
        z, seg = self.sim.render_depth(cfg.width_px, cfg.height_px, self.view, self.projection)
        return metric_depth(z, cfg.far_m * cfg.near_m, cfg.far_m - cfg.near_m, cfg.far_m, cfg.max_range_m), seg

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
        depth, seg = self.render()
        person, arm = segment_masks(seg, np.fromiter(obstacle_ids, dtype=np.int64), int(arm_id))
        self._buffer.append(DepthFrame(self.add_noise(depth), person, arm, np.array(arm_q_rad, dtype=float)))
        return self._buffer[0]
