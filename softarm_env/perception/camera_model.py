"""Pinhole camera geometry shared by the simulated sensor and the depth tables.

Depth is z-depth: the distance along the optical axis, in metres. Pixel (row, col) has
row 0 at the top of the image, as pybullet's getCameraImage returns it. Pixel rays are
scaled so their forward component is 1: a point at ray parameter t has depth t.

Sample points follow pybullet's TinyRenderer, measured here: pixel (row, col) samples
normalised image coordinates x = 2 col / W - 1, y = 1 - 2 (row + 1) / H (half a pixel
off the pixel centre in both axes).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from .kernels import depths_and_pixels, image_coords


@dataclass(frozen=True)
class PinholeCamera:
    position_m: tuple[float, float, float]
    look_at_m: tuple[float, float, float]
    up: tuple[float, float, float]
    vertical_fov_deg: float
    width_px: int
    height_px: int
    near_m: float
    far_m: float

    @property
    def n_pixels(self) -> int:
        return self.width_px * self.height_px

    @property
    def aspect(self) -> float:
        return self.width_px / self.height_px

    def axes(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(forward, right, image-up) unit vectors in the world frame (computed once; do
        not modify)."""
        return self._axes

    @cached_property
    def _axes(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        eye = np.asarray(self.position_m, float)
        forward = np.asarray(self.look_at_m, float) - eye
        forward /= np.linalg.norm(forward)
        right = np.cross(forward, np.asarray(self.up, float))
        right /= np.linalg.norm(right)
        up = np.cross(right, forward)
        for axis in (forward, right, up):
            axis.setflags(write=False)
        return forward, right, up

    @cached_property
    def tan_half_fov(self) -> float:
        """tan of half the vertical field of view."""
        return np.tan(np.radians(self.vertical_fov_deg) / 2.0)

    def ray_directions(self) -> np.ndarray:
        """World directions (H*W, 3) of the pixel samples, forward component 1, row-major
        (computed once; do not modify)."""
        return self._rays

    @cached_property
    def _rays(self) -> np.ndarray:
        forward, right, up = self.axes()
        tan_v = self.tan_half_fov
        cols = (2.0 * np.arange(self.width_px) / self.width_px - 1.0) * tan_v * self.aspect
        rows = (1.0 - 2.0 * (np.arange(self.height_px) + 1.0) / self.height_px) * tan_v
        x, y = np.meshgrid(cols, rows)
        rays = forward[None, :] + x.reshape(-1, 1) * right[None, :] + y.reshape(-1, 1) * up[None, :]
        rays.setflags(write=False)
        return rays

    def view_components(self, points_m: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Components (...,) along the forward (z-depth), right and image-up axes of world
        points (..., 3) relative to the camera (m)."""
        forward, right, up = self.axes()
        rel = np.asarray(points_m, float) - np.asarray(self.position_m, float)
        return rel @ forward, rel @ right, rel @ up

    def project(self, points_m: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(row, col, depth) of world points (..., 3); row/col are fractional pixel coords."""
        depth, right, up = self.view_components(points_m)
        tan_v = self.tan_half_fov
        row, col = image_coords(
            depth.reshape(-1), right.reshape(-1), up.reshape(-1), tan_v * self.aspect, tan_v, self.width_px, self.height_px
        )
        return row.reshape(depth.shape)[()], col.reshape(depth.shape)[()], depth  # [()]: a scalar for one point

    def pixel_of(self, points_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Depth (N,) of points (N, 3) and the flat index (N,) of the pixel each falls in,
        -1 outside the image or in front of the near plane."""
        points = np.ascontiguousarray(points_m, dtype=np.float64)
        if points.ndim != 2 or points.shape[1] != 3:
            raise ValueError(f"pixel_of needs points of shape (N, 3), got {points.shape}")
        forward, right, up = self.axes()
        tan_v = self.tan_half_fov
        return depths_and_pixels(
            points,
            self._origin,
            forward,
            right,
            up,
            tan_v * self.aspect,
            tan_v,
            self.width_px,
            self.height_px,
            self.near_m,
        )

    @cached_property
    def _origin(self) -> np.ndarray:
        origin = np.array(self.position_m, dtype=np.float64)  # a copy: read-only, the caller's untouched
        origin.setflags(write=False)
        return origin

    def pixel_footprint_m(self, depth_m: float) -> float:
        """Side of one pixel's footprint at a given depth (m)."""
        return 2.0 * depth_m * np.tan(np.radians(self.vertical_fov_deg) / 2.0) / self.height_px

    def key(self) -> dict:
        """Everything that changes the depth a pixel sees (for cache keys)."""
        return {
            k: getattr(self, k)
            for k in ("position_m", "look_at_m", "up", "vertical_fov_deg", "width_px", "height_px", "near_m", "far_m")
        }
