"""The geometric C-obstacle of the people, without cameras: a privileged perception.

`GroundTruthPerception` has the interface of `sensors.SensingPipeline` (reset,
maybe_capture, percept, grid, cobstacle.full_map) and is what the env uses with
`perception.source: ground_truth`. At every control step it reads the people's part poses
from the world and marks a C-space cell as C-obstacle when the arm's moving capsules (upper
arm, forearm) at the cell's centre come within `perception.margin_m` of a person's part:
capsule-capsule distances in closed form, capsule-box distances by a golden-section search
along the arm's segment (the distance to a box is convex along it). Only the cells near q
are evaluated, as the controller needs. Tables and fixed bodies are not people, as for the
cameras.

`geometric_distance` / `geometric_cobstacle` are the slow pybullet closest-point versions
the tests check the fast one against.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..config import BodyPartConfig, ConfigError, EnvConfig, PerceptionConfig
from ..perception import CSpaceGrid, NeighbourhoodResult
from ..robot.kinematics import MOVING_LINK_INDICES, ArmKinematics
from ..robot.robot import ArmBody
from ..sensors.pipeline import Percept, SensingPipeline
from ..sim import PhysicsClient
from .people import People

GOLDEN_ITERATIONS = 40  # golden-section steps along a segment: the bracket shrinks to 0.618^40 ~ 4e-9 of it


# ---------------------------------------------------------------------------- distances
def segment_segment_distance(p0: np.ndarray, p1: np.ndarray, q0: np.ndarray, q1: np.ndarray) -> np.ndarray:
    """Closest distance (...,) between segments p0-p1 and q0-q1 (..., 3), broadcast; a
    segment of zero length is a point (Ericson, Real-Time Collision Detection, 5.1.9)."""
    d1, d2, r = p1 - p0, q1 - q0, p0 - q0
    a, e, f = (d1 * d1).sum(-1), (d2 * d2).sum(-1), (d2 * r).sum(-1)
    c, b = (d1 * r).sum(-1), (d1 * d2).sum(-1)
    eps = 1e-12
    denom = a * e - b * b
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.where(denom > eps, np.clip((b * f - c * e) / np.where(denom > eps, denom, 1.0), 0.0, 1.0), 0.0)
        s = np.where(a > eps, s, 0.0)
        t = np.where(e > eps, (b * s + f) / np.where(e > eps, e, 1.0), 0.0)
        # t outside [0, 1]: clamp it and recompute s for the clamped t
        t_clamped = np.clip(t, 0.0, 1.0)
        s_re = np.where(a > eps, np.clip((t_clamped * b - c) / np.where(a > eps, a, 1.0), 0.0, 1.0), 0.0)
        s = np.where((t < 0.0) | (t > 1.0), s_re, s)
        t = t_clamped
    closest_p = p0 + s[..., None] * d1
    closest_q = q0 + t[..., None] * d2
    return np.linalg.norm(closest_p - closest_q, axis=-1)


def point_box_distance(points: np.ndarray, centre: np.ndarray, rotation: np.ndarray, half: np.ndarray) -> np.ndarray:
    """Distance (...,) from points (..., 3) to a box (centre (3,), rotation (3, 3) whose
    columns are the box's axes, half extents (3,)); 0 inside."""
    local = (points - centre) @ rotation
    outside = np.maximum(np.abs(local) - half, 0.0)
    return np.linalg.norm(outside, axis=-1)


def segment_box_distance(
    p0: np.ndarray, p1: np.ndarray, centre: np.ndarray, rotation: np.ndarray, half: np.ndarray
) -> np.ndarray:
    """Closest distance (N,) between segments p0-p1 (N, 3) and one box: a golden-section
    search of the (convex) point-box distance along each segment."""
    lo, hi = np.zeros(len(p0)), np.ones(len(p0))
    g = (np.sqrt(5.0) - 1.0) / 2.0
    d = p1 - p0

    def f(t: np.ndarray) -> np.ndarray:
        return point_box_distance(p0 + t[:, None] * d, centre, rotation, half)

    x1, x2 = hi - g * (hi - lo), lo + g * (hi - lo)
    f1, f2 = f(x1), f(x2)
    for _ in range(GOLDEN_ITERATIONS):
        left = f1 <= f2  # the minimum lies in [lo, x2], else in [x1, hi]
        hi, lo = np.where(left, x2, hi), np.where(left, lo, x1)
        new_x = np.where(left, hi - g * (hi - lo), lo + g * (hi - lo))
        f_new = f(new_x)
        x1, x2, f1, f2 = (
            np.where(left, new_x, x2),
            np.where(left, x1, new_x),
            np.where(left, f_new, f2),
            np.where(left, f1, f_new),
        )
    ends = np.minimum(f(np.zeros(len(p0))), f(np.ones(len(p0))))
    return np.minimum(np.minimum(f1, f2), ends)


def quaternion_matrix(q_xyzw: np.ndarray) -> np.ndarray:
    """Rotation matrix (3, 3) of a unit quaternion (x, y, z, w)."""
    x, y, z, w = np.asarray(q_xyzw, float) / np.linalg.norm(q_xyzw)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


@dataclass(frozen=True)
class PeopleGeometry:
    """The people's parts at one instant: capsules and spheres as segments (C, 3) + radii
    (C,), boxes as centres (B, 3), rotations (B, 3, 3) and half extents (B, 3), in m."""

    seg0: np.ndarray
    seg1: np.ndarray
    radius_m: np.ndarray
    box_centre: np.ndarray
    box_rotation: np.ndarray
    box_half: np.ndarray

    @staticmethod
    def of(parts: list[tuple[BodyPartConfig, np.ndarray, np.ndarray]]) -> PeopleGeometry:
        """From (part config, position (3,), quaternion xyzw (4,)) per part."""
        seg0, seg1, radius, centres, rotations, halves = [], [], [], [], [], []
        for cfg, pos, quat in parts:
            rot = quaternion_matrix(quat)
            if cfg.shape == "box":
                centres.append(pos)
                rotations.append(rot)
                halves.append(np.asarray(cfg.half_extents_m, float))
                continue
            half_axis = rot[:, 2] * (0.5 * cfg.length_m if cfg.shape == "capsule" else 0.0)
            seg0.append(pos - half_axis)
            seg1.append(pos + half_axis)
            radius.append(cfg.radius_m)
        return PeopleGeometry(
            np.array(seg0, float).reshape(-1, 3),
            np.array(seg1, float).reshape(-1, 3),
            np.array(radius, float),
            np.array(centres, float).reshape(-1, 3),
            np.array(rotations, float).reshape(-1, 3, 3),
            np.array(halves, float).reshape(-1, 3),
        )

    def key(self) -> bytes:
        """The geometry's bytes: equal keys, equal geometry."""
        return b"".join(a.tobytes() for a in (self.seg0, self.seg1, self.radius_m, self.box_centre, self.box_rotation))

    @property
    def empty(self) -> bool:
        return len(self.radius_m) == 0 and len(self.box_half) == 0


def people_geometry(
    sim: PhysicsClient,
    part_of_body: dict[int, BodyPartConfig],
    bodies: list[int],
    within: tuple[np.ndarray, float] | None = None,
) -> PeopleGeometry:
    """The parts `bodies` at their present poses in the world; with within = (centre (3,),
    radius) in m, only the parts that reach into that sphere."""
    client = sim.client
    parts = []
    for body in bodies:
        cfg = part_of_body[body]
        pos, quat = client.getBasePositionAndOrientation(body)
        pos = np.asarray(pos, float)
        extent = np.linalg.norm(cfg.half_extents_m) if cfg.shape == "box" else cfg.radius_m + 0.5 * cfg.length_m
        if within is None or np.linalg.norm(pos - within[0]) - extent <= within[1]:
            parts.append((cfg, pos, np.asarray(quat, float)))
    return PeopleGeometry.of(parts)


def arm_people_distance_m(kin: ArmKinematics, q_rad: np.ndarray, people: PeopleGeometry, cap_m: float = np.inf) -> np.ndarray:
    """Surface distance (N,) in m from the arm's moving capsules at configurations q (N, 3)
    to the nearest person's part (negative = overlap), capped at cap_m."""
    q = np.atleast_2d(np.asarray(q_rad, float))
    out = np.full(len(q), cap_m)
    if people.empty or len(q) == 0:
        return out
    caps = kin.moving_capsules(q)  # (N, S, 3)
    a0, a1, ra = caps.p0, caps.p1, caps.radius_m
    if len(people.radius_m):
        d = segment_segment_distance(a0[:, :, None], a1[:, :, None], people.seg0[None, None], people.seg1[None, None])
        out = np.minimum(out, (d - ra[None, :, None] - people.radius_m[None, None]).min(axis=(1, 2)))
    for c, rot, half in zip(people.box_centre, people.box_rotation, people.box_half):
        for s in range(a0.shape[1]):
            out = np.minimum(out, segment_box_distance(a0[:, s], a1[:, s], c, rot, half) - ra[s])
    return out


# ---------------------------------------------------------------------------- the perception
class _FullMap:
    """`cobstacle.full_map()` of the ground truth (the interface of CObstacleMap's)."""

    def __init__(self, owner: GroundTruthPerception) -> None:
        self.owner = owner

    def full_map(self) -> np.ndarray:
        g = self.owner.grid
        return self.owner.distance_at_cells(np.arange(g.n_cells)) <= self.owner.cfg.margin_m


class GroundTruthPerception:
    """Privileged perception: the people's true geometry, updated at every control step,
    no camera, no occlusion, no latency (see module docstring)."""

    def __init__(
        self,
        people: People,
        sim: PhysicsClient,
        cfg: PerceptionConfig,
        kin: ArmKinematics,
        keep_depth_frames: bool = False,
    ) -> None:
        """people: the world's people (their parts' shapes by body id)."""
        if keep_depth_frames:
            raise ConfigError(
                "perception.source = 'ground_truth' has no camera, so observation.include_depth_image must be false"
            )
        self.sim, self.cfg, self.kin = sim, cfg, kin
        self.part_of_body = {body: p.part for body, p in people.part_of_body.items()}
        self.grid = CSpaceGrid(kin.lower_limit_rad, kin.upper_limit_rad, np.asarray(cfg.grid_resolution_rad))
        self.max_range_m = max((c.max_range_m for c in cfg.cameras), default=4.0)
        centre, radius = kin.reach_sphere()
        self._reach = (centre, radius + cfg.margin_m)
        self.cobstacle = _FullMap(self)
        self.people = PeopleGeometry.of([])
        self._memo = np.full(self.grid.n_cells, np.nan)  # distance per cell (m) for the present people; NaN = not yet
        self.frame_time_s = 0.0

    def reset(self, rng: np.random.Generator) -> None:
        """A new episode (nothing is random here; rng is the pipeline's interface)."""
        self.people = PeopleGeometry.of([])
        self._memo.fill(np.nan)
        self.frame_time_s = 0.0

    def maybe_capture(self, t_s: float, obstacle_ids: list[int], arm_id: int, q_rad: np.ndarray) -> bool:
        """Read the poses of the people's parts `obstacle_ids` now (every call); True."""
        people = people_geometry(self.sim, self.part_of_body, obstacle_ids, self._reach)
        if people.key() != self.people.key():  # the people moved: the cells' distances are stale
            self._memo.fill(np.nan)
        self.people = people
        self.frame_time_s = t_s
        return True

    def distance_at_cells(self, cells: np.ndarray) -> np.ndarray:
        """True arm-to-people distance (K,) in m at the centres of flat cells (K,)
        (memoised per cell while the people stand still)."""
        cells = np.asarray(cells, dtype=np.int64)
        d = self._memo[cells]
        todo = np.isnan(d)
        if todo.any():
            d[todo] = arm_people_distance_m(self.kin, self.grid.centres(cells[todo]), self.people, self.max_range_m)
            self._memo[cells[todo]] = d[todo]
        return d

    def percept(self, q: np.ndarray) -> Percept:
        """The cells within the neighbourhood radius of q's cell centre, marked C-obstacle
        when within the margin of a person, with their true distances."""
        cell = self.grid.nearest_cell(q)
        cells = self.grid.cell_neighbourhood(cell, self.cfg.neighbourhood_radius_rad)
        d = self.distance_at_cells(cells)
        near = NeighbourhoodResult(cells=cells, in_obstacle=d <= self.cfg.margin_m, d_min_m=d)
        at_q = float(arm_people_distance_m(self.kin, q, self.people, self.max_range_m)[0])
        at_cell = float(self.distance_at_cells(np.array([cell]))[0])
        return Percept(
            near=near, d_min_m=at_cell, cartesian_distance_m=at_q, frame_time_s=self.frame_time_s, seen_person_distance_m=at_q
        )


def make_perception(sim: PhysicsClient, cfg: EnvConfig, kin: ArmKinematics, people: People):
    """The env's perception by `perception.source`: the cameras' SensingPipeline or the
    ground truth of `people`."""
    depth = cfg.observation.include_depth_image
    if cfg.perception.source == "ground_truth":
        return GroundTruthPerception(people, sim, cfg.perception, kin, keep_depth_frames=depth)
    return SensingPipeline(sim, cfg.perception, kin, keep_depth_frames=depth)


# ---------------------------------------------------------------------------- pybullet reference (slow)
def geometric_distance(arm: ArmBody, obstacle_ids: list[int], cells_rad: np.ndarray, max_distance_m: float) -> np.ndarray:
    """True distance (K,) in m from the moving links at each cell to the obstacles,
    capped at max_distance_m (negative = penetration). The arm state is restored."""
    sim = arm.sim
    q_saved, qdot_saved = arm.joint_state()
    out = np.full(len(cells_rad), max_distance_m)
    for k, q in enumerate(np.asarray(cells_rad, float)):
        arm.reset(q)
        out[k] = min(
            (
                sim.closest_distance_m(arm.body_id, link, body, max_distance_m)
                for body in obstacle_ids
                for link in MOVING_LINK_INDICES
            ),
            default=max_distance_m,
        )
    arm.reset(q_saved, qdot_saved)
    return out


def geometric_cobstacle(arm: ArmBody, obstacle_ids: list[int], cells_rad: np.ndarray, margin_m: float) -> np.ndarray:
    """Cells (K,) whose moving links come within margin_m of an obstacle."""
    return geometric_distance(arm, obstacle_ids, cells_rad, margin_m + 1e-3) <= margin_m
