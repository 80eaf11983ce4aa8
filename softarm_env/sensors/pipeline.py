"""The sensing pipeline of one env: cameras -> O_DM frames -> C-obstacle and distances.

Camera frames are due at the cameras' own rates; between frames the last C-obstacle holds.
A delivered frame was captured `latency_frames` periods earlier (fewer just after a
reset): its capture time is what the reachability memory (perception.memory) and
`frame_time_s` use.

Owns the pybullet-side cameras and the numpy perception objects; builds or loads the
cached depth tables at construction.
"""

from __future__ import annotations

import contextlib
from collections import deque
from dataclasses import dataclass

import numpy as np

from ..config import ConfigError, PerceptionConfig
from ..perception import CObstacleMap, CSpaceGrid, NeighbourhoodResult, load_or_build_table
from ..perception.depth_table import arm_sides_m, inflation_m
from ..perception.distance import (
    UNKNOWN_SEARCH_M,
    GrownCapsules,
    distance_to_points,
    seen_surface_points,
    unknown_points,
)
from ..perception.kernels import cell_sides_m
from ..perception.memory import ReachabilityMemory, VoxelFlags
from ..perception.memory_kernels import frame_maps
from ..perception.visibility import (
    camera_sphere_exit,
    clear_until_m,
    dilate_min,
    occupied_intervals_m,
    ray_sphere_interval,
)
from ..robot.kinematics import MOVING_CAPSULES, ArmKinematics
from ..sim import PhysicsClient
from .camera import DepthCamera, DepthFrame


@dataclass(frozen=True)
class Percept:
    """What perception says at the current configuration."""

    near: NeighbourhoodResult | None  # cells within the neighbourhood radius of q (d_min not filled); None: no perception
    d_min_m: float  # depth-space distance estimate at q's cell (m)
    cartesian_distance_m: float  # back-projected distance estimate (m)
    frame_time_s: float  # capture time of the frames in use (s; the oldest camera's), not their delivery
    # distance (m) from the arm to the people's surfaces the cameras see, no unseen space (+inf:
    # none seen). An estimate, not a bound: the camera-facing side only, pixel samples (some
    # cm apart at 2 m), frames as old as the C-obstacle's. The privileged source: the true distance.
    seen_person_distance_m: float = np.inf

    def info(self) -> dict:
        """The env's info keys for this percept."""
        return {
            "d_min_m": self.d_min_m,
            "cartesian_distance_m": self.cartesian_distance_m,
            "seen_person_distance_m": self.seen_person_distance_m,
            "c_obstacle_cells_near": 0 if self.near is None else int(self.near.in_obstacle.sum()),
            "frame_time_s": self.frame_time_s,
        }


class ObstacleCentres:
    """The centres (K, 3) rad of a percept's C-obstacle cells near q, read-only, kept while
    the percept's neighbourhood is the same (the arm keeps its cell between frames)."""

    def __init__(self) -> None:
        self._near, self._centres = None, np.empty((0, 3))

    def __call__(self, percept: Percept | None, grid) -> np.ndarray:
        if percept is None:
            return np.empty((0, 3))
        if self._near is not percept.near:
            self._centres = grid.centres(percept.near.cells[percept.near.in_obstacle])
            self._centres.setflags(write=False)
            self._near = percept.near
        return self._centres


MEMORY_PAD_M = 0.1  # the memory's voxel cube reaches this far beyond the arm's reach sphere

# what the observation and the info read without perception
NO_PERCEPT = Percept(None, np.inf, np.inf, np.nan)


class SensingPipeline:
    """Cameras -> per-pixel "possibly occupied from" maps -> C-obstacle and distances."""

    def __init__(
        self,
        sim: PhysicsClient,
        cfg: PerceptionConfig,
        kin: ArmKinematics,
        progress: bool = True,
        keep_depth_frames: bool = False,
    ) -> None:
        """keep_depth_frames: render the floor too (for a depth-image observation);
        otherwise it is left out of the renders (it never hides a person)."""
        self.cfg = cfg
        self.sim = sim
        self.keep_depth_frames = keep_depth_frames
        self.kin = kin
        self.cameras = [DepthCamera(sim, c, cfg.renderer, kin) for c in cfg.cameras]
        self.grid = CSpaceGrid(kin.lower_limit_rad, kin.upper_limit_rad, np.asarray(cfg.grid_resolution_rad))
        shoulder = kin.points(np.zeros(3))["shoulder"]
        self._reach = (shoulder, kin.upper_arm_m + kin.forearm_m + float(kin.radius_m.max()) + UNKNOWN_SEARCH_M)
        # per camera, every pixel: the sides of the parts that never move, grown (the exempt
        # zone's floor) and as they are (the far side behind the arm)
        self.tables, self.table_paths, self._fixed_sides_grown_m, self._fixed_sides_m, self._grow_m = [], [], [], [], []
        for i, cam in enumerate(self.cameras):
            self._check_sees_the_arm(i, cam.model, cfg.cameras[i].max_range_m)
            grow = inflation_m(kin, cam.model, self.grid, cfg.margin_m)
            self._grow_m.append(grow)
            table, path = load_or_build_table(kin, cam.model, self.grid, grow, cfg.cache_dir or None, progress)
            if table.n_entries == 0:
                raise ConfigError(
                    f"perception.cameras[{i}] (camera {i}) never sees the arm in any grid cell; point it at the workspace"
                )
            self.tables.append(table)
            self.table_paths.append(path)
            self._fixed_sides_grown_m.append(arm_sides_m(kin, cam.model, np.zeros(3), grow, moving=False))
            self._fixed_sides_m.append(arm_sides_m(kin, cam.model, np.zeros(3), 0.0, moving=False))
        self.cobstacle = CObstacleMap(self.tables, cfg.margin_m)
        self.frame_period_s = [1.0 / c.frame_rate_hz for c in cfg.cameras]
        self.max_range_m = max(c.max_range_m for c in cfg.cameras)
        self._next_frame_s = [0.0] * len(self.cameras)
        blank = [np.full((c.height_px, c.width_px), np.inf) for c in cfg.cameras]
        self.depth_frames = [f.copy() for f in blank]  # noisy depth per camera (m)
        self.occupied_from_m = [f.copy() for f in blank]  # U per camera (m), all cameras fused
        self.clear_until_m = [f.copy() for f in blank]  # seen free of people up to (m), per camera
        self._person_m = [f.copy() for f in blank]  # seen people's depth (m)
        # the present grown arm's (near, far) side per camera (m): the exempt zone
        self._exempt_m = [(np.full(f.shape, np.inf), np.full(f.shape, -np.inf)) for f in blank]
        self._unknown_start_m = [f.copy() for f in blank]  # S per camera (m): where unseen space starts
        self._arm_masks = [np.zeros(f.shape, dtype=bool) for f in blank]
        self._frame_q_rad = [np.zeros(3) for _ in blank]  # the arm's configuration in each camera's frame
        self._unknown_points, self._person_points = np.empty((0, 3)), np.empty((0, 3))  # unseen; seen people (m)
        self._unknown_spacing_m = 0.0
        self.frame_time_s = 0.0  # capture time of the frames in use (the oldest camera's)
        # capture times of the frames in each camera's latency buffer (the oldest is delivered)
        self._capture_times_s = [deque(maxlen=c.latency_frames + 1) for c in cfg.cameras]
        self._delivered_s = [0.0] * len(self.cameras)  # capture time of each camera's frame in use
        self.memory = self._make_memory() if cfg.memory else None
        self._memory_clear_m = [f.copy() for f in blank]  # clear-until maps, static surfaces hiding (m)
        self._fixed_arm_voxels: np.ndarray | None = None  # the memory's voxels inside the fixed parts
        self.ends_m = [np.full(f.shape, np.inf) for f in blank]  # E per camera (body model)
        self.agains_m = [f.copy() for f in blank]  # U2 per camera (body model)
        self._body_exit_m: list[np.ndarray] | None = None  # per camera (H, W): see _distance_gaps_m

    @property
    def _body_sphere(self) -> tuple[np.ndarray, float]:
        """The sphere (centre (3,), radius m) holding the arm as the C-obstacle test sees it
        (grown, margin counted): a body ray is sampled beyond the body only inside it."""
        centre, radius = self.kin.reach_sphere()
        return centre, radius + max(self._grow_m) + self.cfg.margin_m

    def _make_memory(self) -> ReachabilityMemory:
        """The reachability memory over a cube around the arm's reach sphere."""
        centre, radius = self.kin.reach_sphere()
        cfg = self.cfg
        models = [c.model for c in self.cameras]
        return ReachabilityMemory(
            models, centre, radius + MEMORY_PAD_M, cfg.memory_voxel_m, cfg.person_speed_m_per_s, cfg.margin_m
        )

    def _check_sees_the_arm(self, i: int, camera, max_range_m: float) -> None:
        """ConfigError before any table is built if no pixel ray of camera i meets the
        sphere the arm can reach between the camera's near plane and its range (z-depth
        along the ray's forward component 1)."""
        centre, radius = self.kin.reach_sphere()
        entry_t, exit_t = ray_sphere_interval(np.asarray(camera.position_m, float), camera.ray_directions(), centre, radius)
        sees = (exit_t > camera.near_m) & (entry_t < max_range_m)  # entry < 0: the camera is inside
        if not np.any(sees):
            raise ConfigError(
                f"perception.cameras[{i}] (camera {i}) never sees the arm: no pixel looks, within its range, at the "
                f"sphere of radius {radius:.2f} m around {np.round(centre, 2).tolist()} the arm can "
                f"reach (position_m {camera.position_m}, look_at_m {camera.look_at_m}); point it at the workspace"
            )

    @property
    def obstacle_frames(self) -> list[np.ndarray]:
        """The latest U maps (H, W) per camera (see perception.visibility)."""
        return self.occupied_from_m

    def reset(self, rng: np.random.Generator) -> None:
        for cam, seed in zip(self.cameras, rng.integers(0, 2**63 - 1, size=len(self.cameras))):
            cam.reset(np.random.default_rng(int(seed)))
        self._next_frame_s = [0.0] * len(self.cameras)
        for times in self._capture_times_s:
            times.clear()
        self._delivered_s = [0.0] * len(self.cameras)
        if self.memory is not None:
            self.memory.reset()

    def maybe_capture(self, t_s: float, obstacle_ids: list[int], arm_id: int, q_rad: np.ndarray) -> bool:
        """Capture the cameras whose next frame is due at time t_s (the arm, body arm_id,
        at q_rad); True if any did."""
        due = [i for i in range(len(self.cameras)) if t_s + 1e-9 >= self._next_frame_s[i]]
        if not due:
            return False
        # the floor never hides a person: left out of the render unless the depth image is observed
        scope = contextlib.nullcontext() if self.keep_depth_frames else self.sim.floor_hidden()
        with scope:
            for i in due:
                self._take(i, self.cameras[i].capture(obstacle_ids, arm_id, q_rad))
                self._capture_times_s[i].append(float(t_s))
                self._delivered_s[i] = self._capture_times_s[i][0]
                period = self.frame_period_s[i]
                self._next_frame_s[i] = (np.floor(t_s / period + 1e-9) + 1.0) * period
        self.frame_time_s = min(self._delivered_s)
        # the maps made now are in use until the cameras' next deliveries
        use_for_s = max(self._next_frame_s) - self.frame_time_s
        memory_free = self._remember(due, use_for_s)
        # what one camera cannot see behind the arm, another may have seen free
        models = [c.model for c in self.cameras]
        slack = [dilate_min(c) for c in self.clear_until_m]
        rays = occupied_intervals_m(
            models,
            self.clear_until_m,
            self._person_m,
            self._arm_masks,
            self._exempt_m,
            *self._reach,
            margin_m=self.cfg.margin_m,
            tolerance_m=self.cfg.margin_m,
            clear_slack_m=slack,
            memory_free=memory_free,
            # the body may have moved away from the camera by v_max times the time in use
            thickness_m=self.cfg.body_thickness_m + self.cfg.person_speed_m_per_s * use_for_s if self.cfg.body_model else None,
            arm_sphere=self._body_sphere,
        )
        self.occupied_from_m, self._unknown_start_m = rays.u, rays.start
        self.ends_m, self.agains_m = rays.end, rays.again
        if self.cfg.body_model:
            self.cobstacle.set_frames(self.occupied_from_m, self.ends_m, self.agains_m)
        else:
            self.cobstacle.set_frames(self.occupied_from_m)
        self._unknown_points, self._unknown_spacing_m = unknown_points(
            models,
            self._unknown_start_m,
            self.clear_until_m,
            self._person_m,
            *self._reach,
            exempt=[self._inside_grown_arm(q) for q in self._frame_q_rad],
            tolerance_m=self.cfg.margin_m,
            clear_slack_m=slack,
            gaps_m=self._distance_gaps_m() if self.cfg.body_model else None,
            memory_free=memory_free,
        )
        self._person_points = seen_surface_points([c.model for c in self.cameras], self._person_m)
        return True

    def _remember(self, due: list[int], use_for_s: float) -> VoxelFlags | None:
        """Put the frames just delivered into the memory, each at its own capture time (cameras
        may run at different rates) with the voxels inside the grown arm it shows; the maps
        are in use for use_for_s (s) after the oldest frame's capture. Returns the memory's
        voxels "free until the frame is replaced", or None without memory."""
        if self.memory is None:
            return None
        arm_voxels: dict[bytes, np.ndarray] = {}  # per configuration (bit for bit): cameras due together share it
        for i in due:
            q = self._frame_q_rad[i]
            key = np.asarray(q, dtype=np.float64).tobytes()
            if key not in arm_voxels:
                arm_voxels[key] = self._arm_voxels([q])
            seen = self.memory.seen_free_by(i, self._memory_clear_m[i]) | arm_voxels[key]
            self.memory.add(self._delivered_s[i], seen)
        self.memory.use_until(self.frame_time_s + use_for_s)
        return self.memory.free_until_use

    def _arm_voxels(self, frame_q_rad: list[np.ndarray]) -> np.ndarray:
        """The memory's voxels inside the whole arm (fixed parts too), grown as for the exempt
        zone, at these frames' configurations: free then, as the C-obstacle's exempt zone
        assumes."""
        grow = min(self._grow_m)
        if self._fixed_arm_voxels is None:  # the column and the yaw housing never move
            caps = self.kin.capsules(np.zeros(3))
            fixed = [i for i in range(len(caps.radius_m)) if i not in MOVING_CAPSULES]
            self._fixed_arm_voxels = self.memory.inside_capsules(
                caps.p0[0, fixed], caps.p1[0, fixed], caps.radius_m[fixed], grow
            )
        out = self._fixed_arm_voxels.copy()
        for q in {tuple(q) for q in frame_q_rad}:
            caps = self.kin.moving_capsules(np.asarray(q))
            out |= self.memory.inside_capsules(caps.p0[0], caps.p1[0], caps.radius_m, grow)
        return out

    def _distance_gaps_m(self) -> list[tuple[np.ndarray, np.ndarray]]:
        """Per camera (E, U2) for the Cartesian distance: the body model's gap, ended where the
        ray leaves the body rays' sphere (beyond it they were not sampled)."""
        if self._body_exit_m is None:  # every pixel's exit from the body rays' sphere, once
            centre, radius = self._body_sphere
            self._body_exit_m = [
                camera_sphere_exit(cam.model, centre, radius, np.arange(cam.model.n_pixels)).reshape(
                    cam.model.height_px, cam.model.width_px
                )
                for cam in self.cameras
            ]
        return [
            (end, np.minimum(again, np.maximum(exit_t, end)))
            for end, again, exit_t in zip(self.ends_m, self.agains_m, self._body_exit_m)
        ]

    def _inside_grown_arm(self, q_rad: np.ndarray) -> GrownCapsules:
        """The arm's moving links at q grown by the growth distance (the exempt zone of the
        distance estimate, as of the C-obstacle)."""
        caps = self.kin.moving_capsules(q_rad)
        return GrownCapsules(caps.p0[0], caps.p1[0], caps.radius_m, min(self._grow_m))

    def _take(self, i: int, frame: DepthFrame) -> None:
        """Camera i's delivered frame -> its clear-until map, people, arm mask, exempt zone."""
        cam = self.cameras[i].model
        shape = (cam.height_px, cam.width_px)
        self.depth_frames[i] = frame.depth_m
        # the arm's far side is only read where the arm is the first surface
        arm_back = arm_sides_m(
            self.kin, cam, frame.arm_q_rad, pixels=np.flatnonzero(frame.arm), fixed_sides_m=self._fixed_sides_m[i]
        )[1].reshape(shape)
        self.clear_until_m[i] = clear_until_m(frame.depth_m, frame.person, frame.arm, arm_back, self.cfg.dropout_fill)
        # for the memory, a static surface (table, floor) hides what lies behind it; the seen
        # people (frame.obstacle_m); unseen: behind the arm, or dropped out
        self._memory_clear_m[i], self._person_m[i], self._arm_masks[i] = frame_maps(
            np.asarray(frame.depth_m, dtype=np.float64),
            np.asarray(frame.person, dtype=np.bool_),
            np.asarray(frame.arm, dtype=np.bool_),
            self.clear_until_m[i],
        )
        self._frame_q_rad[i] = frame.arm_q_rad
        t = self.tables[i]
        near, far = cell_sides_m(
            t.cell_offsets,
            t.pixel,
            t.front_mm,
            t.back_mm,
            self.grid.nearest_cell(frame.arm_q_rad),
            *self._fixed_sides_grown_m[i],
        )
        self._exempt_m[i] = (near.reshape(shape), far.reshape(shape))

    def percept(self, q: np.ndarray) -> Percept:
        """Perception at q; the neighbourhood is that of q's grid cell."""
        near = self.cobstacle.neighbourhood(q, self.cfg.neighbourhood_radius_rad, snap=True, with_d_min=False)
        caps = self.kin.moving_capsules(q)
        cart = distance_to_points(caps.p0[0], caps.p1[0], caps.radius_m, self._unknown_points, self._unknown_spacing_m)
        seen = distance_to_points(caps.p0[0], caps.p1[0], caps.radius_m, self._person_points, 0.0)
        return Percept(
            near=near,
            d_min_m=self.cobstacle.d_min_at(q),
            cartesian_distance_m=cart,
            frame_time_s=self.frame_time_s,
            seen_person_distance_m=seen,
        )
