"""The one owner of pybullet: a physics client per environment, and every call made on it.

`PhysicsClient` holds a `pybullet_utils.bullet_client.BulletClient` (shipped with pybullet),
which passes its own client id to every call: nothing here or elsewhere relies on
pybullet's global default client, so many environments live in one process. No other
module of the package imports pybullet; results come back as named tuples or arrays,
never as pybullet's positional tuples.
"""

from __future__ import annotations

import contextlib
import os
import sys
import tempfile
from collections.abc import Iterator, Sequence
from typing import NamedTuple

import numpy as np
import pybullet as pb
from pybullet_utils.bullet_client import BulletClient


class DisplayUnavailableError(RuntimeError):
    """render_mode='human' was asked for where no display exists."""


class Contact(NamedTuple):
    """One contact point of the last physics step, seen from body A (the arm)."""

    other_body: int
    other_link: int
    link: int  # link of body A (-1 = its base)
    normal_force_n: float


class DepthImage(NamedTuple):
    zbuffer: np.ndarray  # (H, W) pybullet's non-linear depth buffer in [0, 1]
    segmentation: np.ndarray  # (H, W) body id of the first surface (-1 = none)


class Primitive(NamedTuple):
    """A primitive shape: "capsule" (radius, length along z), "sphere" (radius) or
    "box" (half extents), in metres."""

    shape: str
    radius_m: float = 0.0
    length_m: float = 0.0
    half_extents_m: tuple[float, float, float] = (0.0, 0.0, 0.0)


class PrimitiveScene(NamedTuple):
    """Primitives (N,) as sensors.analytic draws them: kind codes, body ids, centres (N, 3)
    in m, orientations (N, 4) as quaternions (x, y, z, w) turning local z onto a capsule's
    axis, dims (N, 3) in m (capsule: radius, half length; sphere: radius; box: half extents)."""

    kinds: np.ndarray
    bodies: np.ndarray
    centres_m: np.ndarray
    quaternions_xyzw: np.ndarray
    dims_m: np.ndarray


# kind codes of sensors.analytic (capsule, sphere, box), the floor's visual box
_KIND = {"capsule": 0, "sphere": 1, "box": 3}
FLOOR_HALF_EXTENTS_M = (3.0, 3.0, 0.001)


class _BulletClient(BulletClient):
    """BulletClient that connects without an options string (with one, pybullet prints
    'argv[0]=' on stdout at every connect)."""

    def __init__(self, connection_mode: int) -> None:  # noqa: D107 (same state as the parent's)
        self._shapes = {}
        self._pid = os.getpid()
        self._client = pb.connect(connection_mode)


FLOOR_RGBA = (0.85, 0.85, 0.85, 1.0)
# collision filter groups and masks (Bullet's defaults: 1 for moving bodies such as the arm's
# links, 2 for static ones): driven bodies meet the arm's links and static bodies; the floor,
# once driven bodies exist, meets the arm's links only
DRIVEN_GROUP, DRIVEN_MASK = 4, 1 | 2
FLOOR_GROUP, FLOOR_MASK = 8, 1
INVISIBLE_RGBA = (1.0, 1.0, 1.0, 0.0)


class PhysicsClient:
    """A pybullet world (DIRECT, or GUI for render_mode='human') with a floor plane."""

    def __init__(self, physics_dt_s: float, gravity_m_per_s2: float, solver_iterations: int, gui: bool = False) -> None:
        if gui and sys.platform.startswith("linux") and not os.environ.get("DISPLAY"):
            raise DisplayUnavailableError(
                "render_mode='human' needs a display (DISPLAY is not set); use render_mode='rgb_array' on a headless machine"
            )
        self._client: BulletClient | None = _BulletClient(pb.GUI if gui else pb.DIRECT)
        if self._client._client < 0:
            raise RuntimeError("pybullet could not start a physics client")
        c = self._client
        self.physics_dt_s, self.gravity_m_per_s2 = physics_dt_s, gravity_m_per_s2
        c.setTimeStep(physics_dt_s)
        c.setGravity(0.0, 0.0, -gravity_m_per_s2)
        c.setPhysicsEngineParameter(numSolverIterations=solver_iterations, deterministicOverlappingPairs=1)
        # the physics loop's calls, bound once (BulletClient builds a partial per lookup)
        self._step = c.stepSimulation
        self._get_joint_states = c.getJointStates
        self._set_motors = c.setJointMotorControlArray
        self._get_contacts = c.getContactPoints
        self._reset_base = c.resetBasePositionAndOrientation
        self._change_constraint = c.changeConstraint
        self._drives: dict[int, tuple[int, float]] = {}  # driven body -> (its constraint, its force limit N)
        # the static primitive bodies and their last poses, for renderers that draw them
        # without asking pybullet (sensors.analytic): body -> Primitive, body -> (position, quaternion)
        self._primitives: dict[int, Primitive] = {}
        self._poses: dict[int, tuple[Sequence[float], Sequence[float]]] = {}
        self._scene_version = 0  # bumped by every pose or body change
        self._n_bodies = -1  # pybullet's body count when the record was last checked
        self._scene_cache: tuple[int, bool, PrimitiveScene] | None = None
        self.floor_visible = True  # what renders should show (floor_hidden clears it)
        self._floor_shown = True  # what pybullet's visual shape shows now
        self.floor_id = self._add_floor()

    @property
    def client(self) -> BulletClient:
        if self._client is None:
            raise RuntimeError("this physics client is closed")
        return self._client

    @property
    def client_id(self) -> int:
        """pybullet's id of this physics client."""
        return int(self.client._client)

    # ------------------------------------------------------------------ bodies
    def _add_floor(self) -> int:
        c = self.client
        shape = c.createCollisionShape(pb.GEOM_PLANE)
        visual = c.createVisualShape(
            pb.GEOM_BOX,
            halfExtents=list(FLOOR_HALF_EXTENTS_M),
            visualFramePosition=[0.0, 0.0, -FLOOR_HALF_EXTENTS_M[2]],
            rgbaColor=list(FLOOR_RGBA),
        )
        return c.createMultiBody(0.0, shape, visual)

    def create_static_body(
        self,
        primitive: Primitive,
        position_m: Sequence[float],
        rgba: Sequence[float],
        contact_stiffness_n_per_m: float,
        contact_damping_ns_per_m: float,
        lateral_friction: float,
    ) -> int:
        """A massless (static, kinematically posed) body of one primitive with a soft contact."""
        return self._primitive_body(
            primitive, position_m, rgba, contact_stiffness_n_per_m, contact_damping_ns_per_m, lateral_friction
        )

    def create_driven_body(
        self,
        primitive: Primitive,
        position_m: Sequence[float],
        rgba: Sequence[float],
        contact_stiffness_n_per_m: float,
        contact_damping_ns_per_m: float,
        lateral_friction: float,
        mass_kg: float,
        max_force_n: float,
    ) -> int:
        """A body of one primitive and mass_kg with a soft contact, held at its pose by a fixed
        constraint of at most max_force_n (N) that `drive_pose` moves. It collides with the arm's
        moving links and with static bodies but the floor, not with other driven bodies."""
        c = self.client
        body = self._primitive_body(
            primitive, position_m, rgba, contact_stiffness_n_per_m, contact_damping_ns_per_m, lateral_friction, mass_kg
        )
        c.changeDynamics(body, -1, linearDamping=0.0, angularDamping=0.0)
        c.setCollisionFilterGroupMask(body, -1, DRIVEN_GROUP, DRIVEN_MASK)
        if not self._drives:  # the floor stops colliding with driven bodies (it keeps the arm's links)
            c.setCollisionFilterGroupMask(self.floor_id, -1, FLOOR_GROUP, FLOOR_MASK)
        constraint = c.createConstraint(body, -1, -1, -1, pb.JOINT_FIXED, [0.0, 0.0, 0.0], [0.0, 0.0, 0.0], list(position_m))
        c.changeConstraint(constraint, list(position_m), [0.0, 0.0, 0.0, 1.0], maxForce=max_force_n)
        self._drives[body] = (constraint, max_force_n)
        return body

    def set_constraint_erp(self, erp: float) -> None:
        """pybullet's error reduction of (non-contact) constraints, for the whole world."""
        self.client.setPhysicsEngineParameter(erp=erp)

    def drive_pose(self, body: int, position_m: list[float], quaternion_xyzw: list[float]) -> None:
        """Move a driven body's target pose (it follows under its force limit); recorded as
        its pose for the primitive scene."""
        position_m, quaternion_xyzw = list(position_m), list(quaternion_xyzw)
        if self._poses.get(body) == (position_m, quaternion_xyzw):
            return
        self._drive_to(body, position_m, quaternion_xyzw)
        self._record_pose(body, position_m, quaternion_xyzw)

    def _drive_to(self, body: int, position_m: list[float], quaternion_xyzw: list[float]) -> None:
        constraint, max_force_n = self._drives[body]
        self._change_constraint(constraint, position_m, quaternion_xyzw, maxForce=max_force_n)

    def _record_pose(self, body: int, position_m: list[float], quaternion_xyzw: list[float]) -> None:
        self._poses[body] = (position_m, quaternion_xyzw)
        self._scene_version += 1

    def _primitive_body(
        self,
        primitive: Primitive,
        position_m: Sequence[float],
        rgba: Sequence[float],
        contact_stiffness_n_per_m: float,
        contact_damping_ns_per_m: float,
        lateral_friction: float,
        mass_kg: float = 0.0,
    ) -> int:
        c = self.client
        if primitive.shape == "capsule":
            col = c.createCollisionShape(pb.GEOM_CAPSULE, radius=primitive.radius_m, height=primitive.length_m)
            vis = c.createVisualShape(
                pb.GEOM_CAPSULE, radius=primitive.radius_m, length=primitive.length_m, rgbaColor=list(rgba)
            )
        elif primitive.shape == "sphere":
            col = c.createCollisionShape(pb.GEOM_SPHERE, radius=primitive.radius_m)
            vis = c.createVisualShape(pb.GEOM_SPHERE, radius=primitive.radius_m, rgbaColor=list(rgba))
        elif primitive.shape == "box":
            col = c.createCollisionShape(pb.GEOM_BOX, halfExtents=list(primitive.half_extents_m))
            vis = c.createVisualShape(pb.GEOM_BOX, halfExtents=list(primitive.half_extents_m), rgbaColor=list(rgba))
        else:
            raise ValueError(f"primitive shape {primitive.shape!r} is not capsule, sphere or box")
        body = c.createMultiBody(mass_kg, col, vis, basePosition=list(position_m))
        self._primitives[body] = primitive
        self._record_pose(body, list(position_m), [0.0, 0.0, 0.0, 1.0])
        c.changeDynamics(
            body,
            -1,
            contactStiffness=contact_stiffness_n_per_m,
            contactDamping=contact_damping_ns_per_m,
            lateralFriction=lateral_friction,
        )
        return body

    def load_urdf_text(self, urdf: str, use_fixed_base: bool = True) -> int:
        """Load a URDF given as text (written to a temporary file, then removed)."""
        fd, path = tempfile.mkstemp(suffix=".urdf", prefix="softarm_")
        try:
            with os.fdopen(fd, "w", encoding="utf-8") as fh:
                fh.write(urdf)
            return self.client.loadURDF(path, useFixedBase=use_fixed_base)
        finally:
            os.unlink(path)

    def set_link_dynamics(
        self,
        body: int,
        links: Sequence[int],
        lateral_friction: float,
        contact_stiffness_n_per_m: float = 0.0,
        contact_damping_ns_per_m: float = 0.0,
    ) -> None:
        """No velocity damping, the given friction, and a soft contact if stiffness > 0."""
        kwargs: dict = dict(linearDamping=0.0, angularDamping=0.0, lateralFriction=lateral_friction)
        if contact_stiffness_n_per_m > 0:
            kwargs.update(contactStiffness=contact_stiffness_n_per_m, contactDamping=contact_damping_ns_per_m)
        for link in links:
            self.client.changeDynamics(body, link, **kwargs)

    def lateral_friction(self, body: int, link: int = -1) -> float:
        return float(self.client.getDynamicsInfo(body, link)[1])

    def num_joints(self, body: int) -> int:
        return int(self.client.getNumJoints(body))

    # ------------------------------------------------------------------ joints
    def disable_velocity_motors(self, body: int, joints: Sequence[int]) -> None:
        """Turn off pybullet's default joint motors, so only applied torques act."""
        self._set_motors(body, list(joints), pb.VELOCITY_CONTROL, forces=[0.0] * len(joints))

    def set_joint_torques(self, body: int, joints: list[int], torque_nm: list[float]) -> None:
        """Joint torques for the next physics step only."""
        self._set_motors(body, joints, pb.TORQUE_CONTROL, forces=torque_nm)

    def joint_states(self, body: int, joints: list[int]) -> tuple[list[float], list[float]]:
        """Joint angles (rad) and speeds (rad/s) as lists."""
        states = self._get_joint_states(body, joints)
        return [s[0] for s in states], [s[1] for s in states]

    def mass_matrix(self, body: int, q_rad: Sequence[float]) -> np.ndarray:
        """The joint-space inertia matrix M(q) (n, n) in kg*m^2 of a body's joints at q."""
        return np.array(self.client.calculateMassMatrix(body, list(q_rad)))

    def bias_torque_nm(self, body: int, q_rad: Sequence[float], qdot_rad_per_s: Sequence[float]) -> np.ndarray:
        """C(q, qdot) qdot + g(q) (n,) in N*m: the joint torque that holds zero acceleration."""
        zeros = [0.0] * len(q_rad)
        return np.array(self.client.calculateInverseDynamics(body, list(q_rad), list(qdot_rad_per_s), zeros))

    def reset_joint_states(
        self, body: int, joints: Sequence[int], q_rad: Sequence[float], qdot_rad_per_s: Sequence[float]
    ) -> None:
        for j, qj, vj in zip(joints, q_rad, qdot_rad_per_s):
            self.client.resetJointState(body, j, float(qj), float(vj))

    def link_world_positions(self, body: int, links: Sequence[int]) -> np.ndarray:
        """Link frame origins (L, 3) in the world frame (m)."""
        return np.array([s[4] for s in self.client.getLinkStates(body, list(links))])

    # ------------------------------------------------------------------ contacts
    def contacts(self, body: int) -> list[Contact]:
        """Contacts of `body`'s links (not its base) from the last step."""
        return [Contact(c[2], c[4], c[3], c[9]) for c in self._get_contacts(bodyA=body) if c[3] >= 0]

    def contact_forces(self, body: int) -> list[tuple[int, list[float], np.ndarray]]:
        """Contacts of `body`'s links (not its base) from the last step as (link, point on
        `body` (3,) m, force on `body` (3,) N: normal and both friction directions).
        Caveat: where pybullet's manifold has `body` second, it flips the normal for this
        query but not the friction directions; for the arm against the people and the floor
        the signs are right (checked by the balance test on a hand), a new kind of body needs
        the same check."""
        return [
            (c[3], c[5], c[9] * np.array(c[7]) + c[10] * np.array(c[11]) + c[12] * np.array(c[13]))
            for c in self._get_contacts(bodyA=body)
            if c[3] >= 0
        ]

    def joint_axes_world(self, body: int, joints: Sequence[int]) -> tuple[np.ndarray, np.ndarray]:
        """Each joint's unit axis (J, 3) and a point on it (J, 3), in the world frame (m),
        for revolute joints whose axis passes through the child link's frame origin."""
        c = self.client
        states = c.getLinkStates(body, list(joints), computeForwardKinematics=True)
        axes = [
            np.array(c.getMatrixFromQuaternion(s[5])).reshape(3, 3) @ np.array(c.getJointInfo(body, j)[13])
            for s, j in zip(states, joints)
        ]
        return np.array(axes), np.array([s[4] for s in states])

    def closest_distance_m(self, body_a: int, link_a: int | None, body_b: int, max_distance_m: float) -> float:
        """Smallest signed distance (m; negative = penetration) between a link of body A
        (every link and the base if link_a is None) and body B, or max_distance_m if they
        are farther apart."""
        if link_a is None:
            points = self.client.getClosestPoints(body_a, body_b, max_distance_m)
        else:
            points = self.client.getClosestPoints(body_a, body_b, max_distance_m, linkIndexA=link_a)
        return min((p[8] for p in points), default=max_distance_m)

    def set_base_pose(self, body: int, position_m: list[float], quaternion_xyzw: list[float]) -> None:
        """Move a static body's base (position (3,) m, quaternion (4,) xyzw; copied as lists
        for the primitive scene). A body already at exactly this pose is left alone: a static
        body does not move by itself, so pybullet is not called and the scene stays as it was."""
        position_m, quaternion_xyzw = list(position_m), list(quaternion_xyzw)
        driven = body in self._drives  # may have been pushed off its recorded pose: always put
        if not driven and self._poses.get(body) == (position_m, quaternion_xyzw):
            return
        self._reset_base(body, position_m, quaternion_xyzw)
        if driven:  # at rest there, its target with it
            self.client.resetBaseVelocity(body, [0.0, 0.0, 0.0], [0.0, 0.0, 0.0])
            self._drive_to(body, position_m, quaternion_xyzw)
        self._record_pose(body, position_m, quaternion_xyzw)

    def remove_body(self, body: int) -> None:
        if body in self._drives:
            self.client.removeConstraint(self._drives.pop(body)[0])
        self.client.removeBody(body)
        self._primitives.pop(body, None)
        self._poses.pop(body, None)
        self._scene_version += 1

    def _forget_removed_bodies(self) -> None:
        """Drop the record of bodies removed through the client directly (pybullet reuses
        their ids), checked whenever pybullet's body count has changed."""
        c = self.client
        n = c.getNumBodies()
        if n == self._n_bodies:
            return
        self._n_bodies = n
        live = {c.getBodyUniqueId(i) for i in range(n)}
        for body in [b for b in self._primitives if b not in live]:
            del self._primitives[body], self._poses[body]
            self._drives.pop(body, None)
            self._scene_version += 1

    def primitive_scene(self) -> PrimitiveScene:
        """The static primitive bodies made by create_static_body at their last poses, and
        the floor's box while floor_visible (kept until a pose or body changes)."""
        self._forget_removed_bodies()
        cache = self._scene_cache
        if cache is not None and cache[0] == self._scene_version and cache[1] == self.floor_visible:
            return cache[2]
        bodies = list(self._primitives)
        prims = [self._primitives[b] for b in bodies]
        poses = [self._poses[b] for b in bodies]
        centres = np.array([p[0] for p in poses], dtype=float).reshape(-1, 3)
        quats = np.array([p[1] for p in poses], dtype=float).reshape(-1, 4)
        dims = np.array(
            [(p.radius_m, 0.5 * p.length_m, 0.0) if p.shape != "box" else p.half_extents_m for p in prims], dtype=float
        ).reshape(-1, 3)
        kinds = [_KIND[p.shape] for p in prims]
        if self.floor_visible:
            bodies.append(self.floor_id)
            kinds.append(_KIND["box"])
            centres = np.vstack([centres, [0.0, 0.0, -FLOOR_HALF_EXTENTS_M[2]]])
            quats = np.vstack([quats, [0.0, 0.0, 0.0, 1.0]])
            dims = np.vstack([dims, FLOOR_HALF_EXTENTS_M])
        scene = PrimitiveScene(
            np.array(kinds, dtype=np.int64),
            np.array(bodies, dtype=np.int64),
            centres,
            quats,
            dims,
        )
        self._scene_cache = (self._scene_version, self.floor_visible, scene)
        return scene

    def step(self) -> None:
        self._step()

    def set_time_step(self, dt_s: float) -> None:
        """The physics step (s) of the following steps."""
        c = self.client
        c.setTimeStep(dt_s)
        # pybullet turns a constraint's maxForce into an impulse with the step of the moment it
        # is set: set again, or a drive would push with its force times the step ratio
        for constraint, max_force_n in self._drives.values():
            c.changeConstraint(constraint, maxForce=max_force_n)

    # ------------------------------------------------------------------ rendering
    def view_matrix(self, eye_m: Sequence[float], target_m: Sequence[float], up: Sequence[float]) -> tuple:
        return self.client.computeViewMatrix(list(eye_m), list(target_m), list(up))

    def orbit_view_matrix(self, target_m: Sequence[float], distance_m: float, yaw_deg: float, pitch_deg: float) -> tuple:
        """View from a camera orbiting `target_m` (z up)."""
        return self.client.computeViewMatrixFromYawPitchRoll(list(target_m), distance_m, yaw_deg, pitch_deg, 0.0, 2)

    def projection_matrix(self, vertical_fov_deg: float, aspect: float, near_m: float, far_m: float) -> tuple:
        return self.client.computeProjectionMatrixFOV(vertical_fov_deg, aspect, near_m, far_m)

    def render_depth(self, width_px: int, height_px: int, view: tuple, projection: tuple) -> DepthImage:
        """TinyRenderer z-buffer and segmentation mask (no shadows)."""
        self._show_floor(self.floor_visible)
        _, _, _, zbuf, seg = self.client.getCameraImage(
            width_px, height_px, view, projection, renderer=pb.ER_TINY_RENDERER, shadow=0
        )
        shape = (height_px, width_px)
        return DepthImage(np.reshape(np.asarray(zbuf, dtype=np.float64), shape), np.reshape(np.asarray(seg), shape))

    def render_rgb(self, width_px: int, height_px: int, view: tuple, projection: tuple) -> np.ndarray:
        """RGB image (H, W, 3) uint8."""
        self._show_floor(self.floor_visible)
        _, _, rgba, _, _ = self.client.getCameraImage(width_px, height_px, view, projection, renderer=pb.ER_TINY_RENDERER)
        return np.reshape(np.asarray(rgba, dtype=np.uint8), (height_px, width_px, 4))[..., :3].copy()

    def render_orbit(self, rc) -> np.ndarray:
        """RGB image (H, W, 3) uint8 from the orbiting camera of a RenderConfig `rc` (its
        view and projection computed once per client)."""
        key = (
            tuple(rc.camera_target_m),
            rc.camera_distance_m,
            rc.camera_yaw_deg,
            rc.camera_pitch_deg,
            rc.vertical_fov_deg,
            rc.width_px,
            rc.height_px,
            rc.near_m,
            rc.far_m,
        )
        if getattr(self, "_orbit", (None,))[0] != key:
            view = self.orbit_view_matrix(rc.camera_target_m, rc.camera_distance_m, rc.camera_yaw_deg, rc.camera_pitch_deg)
            projection = self.projection_matrix(rc.vertical_fov_deg, rc.width_px / rc.height_px, rc.near_m, rc.far_m)
            self._orbit = (key, view, projection)
        return self.render_rgb(rc.width_px, rc.height_px, *self._orbit[1:])

    def _show_floor(self, shown: bool) -> None:
        """Make pybullet's floor visual shape visible or transparent, if it is not already."""
        if shown != self._floor_shown:
            self.client.changeVisualShape(self.floor_id, -1, rgbaColor=list(FLOOR_RGBA if shown else INVISIBLE_RGBA))
            self._floor_shown = shown

    @contextlib.contextmanager
    def floor_hidden(self) -> Iterator[None]:
        """Renders inside leave the floor out (TinyRenderer skips transparent shapes;
        the floor is most of a depth render's cost and never hides anything above it).
        pybullet's floor is made transparent only if TinyRenderer renders inside."""
        before = self.floor_visible
        self.floor_visible = False
        try:
            yield
        finally:
            self.floor_visible = before
            if before and self.connected:
                self._show_floor(True)

    # ------------------------------------------------------------------ lifetime
    @property
    def connected(self) -> bool:
        return self._client is not None and bool(self._client.isConnected())

    def close(self) -> None:
        """Disconnect; safe to call more than once."""
        if self._client is not None:
            if self._client.isConnected():
                self._client.disconnect()
            self._client = None
