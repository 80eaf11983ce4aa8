"""The sensing pipeline of one env: cameras -> O_DM frames -> C-obstacle and distances.

Camera frames are due at the cameras' own rates; between frames the last C-obstacle holds.

Owns the pybullet-side cameras and the pure-numpy perception objects; builds or loads the
cached depth tables at construction.
"""

from __future__ import annotations

import contextlib
from dataclasses import dataclass

import numpy as np

from ..config import PerceptionConfig
from ..perception import CObstacleMap, CSpaceGrid, NeighbourhoodResult, load_or_build_table
from ..perception.depth_table import inflation_m
from ..perception.distance import distance_to_segments, grey_segments
from ..robot.kinematics import ArmKinematics
from ..sim import PhysicsClient
from .camera import DepthCamera


@dataclass(frozen=True)
class Percept:
    """What perception says at the current configuration."""

    near: NeighbourhoodResult      # cells within the neighbourhood radius of q (d_min not filled)
    d_min_m: float                 # depth-space distance estimate at q's cell (m)
    cartesian_distance_m: float    # back-projected distance estimate (m)
    frame_time_s: float            # capture time of the frames in use (s)

    def info(self) -> dict:
        """The env's info keys for this percept."""
        return {"d_min_m": self.d_min_m, "cartesian_distance_m": self.cartesian_distance_m,
                "c_obstacle_cells_near": int(self.near.in_obstacle.sum()), "frame_time_s": self.frame_time_s}


# info keys without perception
NO_PERCEPT_INFO = {"d_min_m": np.inf, "cartesian_distance_m": np.inf, "c_obstacle_cells_near": 0,
                   "frame_time_s": np.nan}


class SensingPipeline:
    def __init__(self, sim: PhysicsClient, cfg: PerceptionConfig, kin: ArmKinematics,
                 progress: bool = True, keep_depth_frames: bool = False) -> None:
        """keep_depth_frames: render every frame even with no person in the world (for a
        depth-image observation); otherwise an empty world's O_DM is known to be empty."""
        self.cfg = cfg
        self.sim = sim
        self.keep_depth_frames = keep_depth_frames
        self.kin = kin
        self.cameras = [DepthCamera(sim, c) for c in cfg.cameras]
        self.grid = CSpaceGrid(kin.lower_limit_rad, kin.upper_limit_rad, np.asarray(cfg.grid_resolution_rad))
        self.tables, self.table_paths = [], []
        for cam in self.cameras:
            grow = inflation_m(kin, cam.model, self.grid, cfg.margin_m)
            table, path = load_or_build_table(kin, cam.model, self.grid, grow, cfg.cache_dir or None, progress)
            self.tables.append(table)
            self.table_paths.append(path)
        self.cobstacle = CObstacleMap(self.tables, cfg.margin_m)
        self.frame_period_s = [1.0 / c.frame_rate_hz for c in cfg.cameras]
        self.max_range_m = max(c.max_range_m for c in cfg.cameras)
        self._next_frame_s = [0.0] * len(self.cameras)
        self.obstacle_frames = [np.full((c.height_px, c.width_px), np.inf) for c in cfg.cameras]
        self.depth_frames = [f.copy() for f in self.obstacle_frames]
        self._segments = [grey_segments(c.model, f) for c, f in zip(self.cameras, self.obstacle_frames)]
        self.frame_time_s = 0.0

    def reset(self, rng: np.random.Generator) -> None:
        for cam, seed in zip(self.cameras, rng.integers(0, 2**63 - 1, size=len(self.cameras))):
            cam.reset(np.random.default_rng(int(seed)))
        self._next_frame_s = [0.0] * len(self.cameras)

    def maybe_capture(self, t_s: float, obstacle_ids: list[int]) -> bool:
        """Capture the cameras whose next frame is due at time t_s; True if any did."""
        due = [i for i in range(len(self.cameras)) if t_s + 1e-9 >= self._next_frame_s[i]]
        if not due:
            return False
        render = bool(obstacle_ids) or self.keep_depth_frames
        # O_DM only needs what can hide a person: without a depth-image observation the
        # floor is left out of the render (same O_DM, a third of the cost)
        scope = contextlib.nullcontext() if self.keep_depth_frames or not render else self.sim.floor_hidden()
        with scope:
            for i in due:
                if render:
                    self.depth_frames[i], self.obstacle_frames[i] = self.cameras[i].capture(obstacle_ids)
                else:  # nobody in the world: O_DM has no obstacle pixel
                    self.obstacle_frames[i] = np.full_like(self.obstacle_frames[i], np.inf)
                period = self.frame_period_s[i]
                self._next_frame_s[i] = (np.floor(t_s / period + 1e-9) + 1.0) * period
        self.cobstacle.set_frames(self.obstacle_frames)
        self._segments = [grey_segments(c.model, f) for c, f in zip(self.cameras, self.obstacle_frames)]
        self.frame_time_s = t_s
        return True

    def percept(self, q: np.ndarray) -> Percept:
        """Perception at q; the neighbourhood is that of q's grid cell."""
        if self.cobstacle.empty:
            nothing = np.empty(0, dtype=np.int64)
            return Percept(near=NeighbourhoodResult(nothing, np.zeros(0, bool), np.zeros(0)),
                           d_min_m=np.inf, cartesian_distance_m=np.inf, frame_time_s=self.frame_time_s)
        near = self.cobstacle.neighbourhood(q, self.cfg.neighbourhood_radius_rad, snap=True, with_d_min=False)
        caps = self.kin.moving_capsules(q)
        # several cameras: the unknown region is the intersection of each camera's obstacle
        # plus grey area, so its distance is at least the largest per-camera one
        cart = max(distance_to_segments(caps.p0[0], caps.p1[0], caps.radius_m, near, far)
                   for near, far in self._segments)
        return Percept(near=near, d_min_m=self.cobstacle.d_min_at(q), cartesian_distance_m=cart,
                       frame_time_s=self.frame_time_s)
