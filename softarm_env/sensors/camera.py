"""Simulated depth camera: renders the pybullet world, returns metric depth with noise,
dropout, a range limit and latency, and the obstacle depth map O_DM of the people.

O_DM keeps the pixels whose first surface belongs to a person (pybullet's segmentation
mask), so the arm and the static background (floor, column, fixed bodies) are removed, as
a background subtraction and a robot mask would. Where the arm hides a person, those
pixels hold no obstacle: the person is only seen where the camera sees it.
"""

from __future__ import annotations

from collections import deque
from typing import Iterable

import numpy as np

from ..config import CameraConfig
from ..perception.camera_model import PinholeCamera
from ..sim import PhysicsClient


def pinhole_from_config(cfg: CameraConfig) -> PinholeCamera:
    return PinholeCamera(tuple(cfg.position_m), tuple(cfg.look_at_m), tuple(cfg.up), cfg.vertical_fov_deg,
                         cfg.width_px, cfg.height_px, cfg.near_m, cfg.far_m)


class DepthCamera:
    """One fixed depth camera in a physics client."""

    def __init__(self, sim: PhysicsClient, cfg: CameraConfig) -> None:
        self.sim = sim
        self.cfg = cfg
        self.model = pinhole_from_config(cfg)
        self.view = sim.view_matrix(cfg.position_m, cfg.look_at_m, cfg.up)
        self.projection = sim.projection_matrix(cfg.vertical_fov_deg, self.model.aspect, cfg.near_m, cfg.far_m)
        self.rng = np.random.default_rng(0)
        self._buffer: deque[tuple[np.ndarray, np.ndarray]] = deque(maxlen=cfg.latency_frames + 1)

    def reset(self, rng: np.random.Generator) -> None:
        self.rng = rng
        self._buffer.clear()

    def render(self) -> tuple[np.ndarray, np.ndarray]:
        """Noise-free z-depth (H, W) in metres (+inf beyond range) and segmentation ids."""
        cfg = self.cfg
        z, seg = self.sim.render_depth(cfg.width_px, cfg.height_px, self.view, self.projection)
        depth = cfg.far_m * cfg.near_m / (cfg.far_m - (cfg.far_m - cfg.near_m) * z)
        depth[(z >= 1.0) | (depth > cfg.max_range_m)] = np.inf
        return depth, seg

    def noise_std_m(self, depth_m: np.ndarray) -> np.ndarray:
        return self.cfg.noise_std_base_m + self.cfg.noise_std_per_m2 * depth_m**2

    def add_noise(self, depth_m: np.ndarray) -> np.ndarray:
        """Seeded noise growing with depth, range limit, and dropout (+inf) pixels."""
        finite = np.isfinite(depth_m)
        noisy = depth_m + self.rng.standard_normal(depth_m.shape) * np.where(finite, self.noise_std_m(
            np.where(finite, depth_m, 0.0)), 0.0)
        dropped = self.rng.random(depth_m.shape) < self.cfg.dropout_probability
        noisy[dropped | (noisy > self.cfg.max_range_m) | ~finite] = np.inf
        return noisy

    def capture(self, obstacle_ids: Iterable[int]) -> tuple[np.ndarray, np.ndarray]:
        """Take a frame now; returns the (noisy full depth, O_DM) delivered after the
        camera's latency (the oldest frame in the buffer)."""
        depth, seg = self.render()
        noisy = self.add_noise(depth)
        ids = np.fromiter(obstacle_ids, dtype=np.int64)
        person = np.isin(seg, ids) if ids.size else np.zeros(seg.shape, dtype=bool)
        obstacle = np.where(person, noisy, np.inf)
        self._buffer.append((noisy, obstacle))
        return self._buffer[0]
