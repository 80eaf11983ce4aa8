"""The analytic depth camera (sensors/analytic.py): its compiled casts against their numpy
references, and its frames against pybullet's TinyRenderer on a few scenes."""

from __future__ import annotations

import contextlib

import gymnasium as gym
import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import softarm_env  # noqa: F401
from softarm_env.config import ConfigError, EnvConfig
from softarm_env.perception.camera_model import PinholeCamera
from softarm_env.sensors import analytic
from softarm_env.sensors.camera import DepthCamera
from softarm_env.sim import PhysicsClient, Primitive

CAMERA = PinholeCamera((1.5, -1.2, 1.3), (0.25, 0.0, 0.35), (0.0, 0.0, 1.0), 50.0, 16, 12, 0.1, 5.0)
coords = st.floats(-0.6, 0.6)
sizes = st.floats(0.02, 0.4)


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


@st.composite
def primitives(draw):
    """(kind, centre (3,), frame (3, 3), dims (3,)) of a random primitive near the workspace."""
    kind = draw(st.sampled_from([analytic.CAPSULE, analytic.SPHERE, analytic.CYLINDER, analytic.BOX]))
    centre = np.array([draw(coords), draw(coords), draw(st.floats(0.0, 0.8))])
    quat = np.array([draw(st.floats(-1, 1)) for _ in range(4)])
    assume(np.linalg.norm(quat) > 0.1)
    frame = analytic.frames_from_quaternions(_unit(quat)[None])[0]
    half = draw(st.one_of(st.just(0.0), sizes)) if kind == analytic.CAPSULE else draw(sizes)
    dims = np.array([draw(sizes), half, draw(sizes)])
    return kind, centre, frame, dims


def _inside(kind: int, centre: np.ndarray, frame: np.ndarray, dims: np.ndarray, point: np.ndarray) -> bool:
    local = (point - centre) @ frame
    if kind == analytic.BOX:
        return bool(np.all(np.abs(local) <= dims + 1e-9))
    if kind == analytic.SPHERE:
        return bool(np.linalg.norm(local) <= dims[0] + 1e-9)
    along = np.clip(local[2], -dims[1], dims[1])
    radial = np.hypot(local[0], local[1])
    if kind == analytic.CYLINDER:
        return bool(abs(local[2]) <= dims[1] and radial <= dims[0])
    return bool(np.linalg.norm(local - np.array([0.0, 0.0, along])) <= dims[0] + 1e-9)


@settings(max_examples=80, deadline=None)
@given(primitives(), st.integers(0, 2**32 - 1))
def test_one_primitive_cast_matches_its_numpy_reference(prim, seed):
    kind, centre, frame, dims = prim
    rng = np.random.default_rng(seed)
    origin = centre + _unit(rng.normal(size=3)) * rng.uniform(0.0, 2.5)
    assume(not _inside(kind, centre, frame, dims, origin))
    # rays towards the primitive, rays past it, and rays along its axis (the parallel cases)
    toward = (centre + rng.normal(scale=0.3, size=(40, 3))) - origin
    rays = np.vstack([toward, rng.normal(size=(20, 3)), frame[:, 2], -frame[:, 2], frame[:, 0]])
    rays = rays * rng.uniform(0.2, 3.0, size=(len(rays), 1))
    got = analytic.hit_distances(origin, np.ascontiguousarray(rays), kind, centre, np.ascontiguousarray(frame), dims)
    want = analytic.hit_distances_reference(origin, rays, kind, centre, frame, dims)
    np.testing.assert_array_equal(np.isfinite(got), np.isfinite(want))
    np.testing.assert_allclose(got[np.isfinite(got)], want[np.isfinite(want)], rtol=1e-9, atol=1e-9)
    hit = np.isfinite(got)
    if hit.any():  # a hit lies on the surface: just inside, the point is in the primitive
        points = origin + (got[hit, None] + 1e-7) * rays[hit]
        assert all(_inside(kind, centre, frame, dims + 1e-6, p) for p in points)


@settings(max_examples=25, deadline=None)
@given(st.lists(primitives(), min_size=0, max_size=6), st.floats(0.5, 5.0))
def test_scene_cast_with_pixel_windows_matches_the_reference_over_every_pixel(prims, max_range_m):
    assume(all(not _inside(k, c, f, d, np.asarray(CAMERA.position_m)) for k, c, f, d in prims))
    kinds = np.array([p[0] for p in prims], dtype=np.int64)
    bodies = np.arange(len(prims), dtype=np.int64) + 3
    centres = np.array([p[1] for p in prims]).reshape(-1, 3)
    frames = np.array([p[2] for p in prims]).reshape(-1, 3, 3)
    dims = np.array([p[3] for p in prims]).reshape(-1, 3)
    max_range_m = min(max_range_m, CAMERA.far_m)
    assume(max_range_m > CAMERA.near_m)
    depth, seg = analytic.AnalyticRenderer(CAMERA, max_range_m).render(kinds, bodies, centres, frames, dims)
    want_depth, want_seg = analytic.cast_scene_reference(CAMERA, max_range_m, kinds, bodies, centres, frames, dims)
    np.testing.assert_allclose(depth, want_depth, rtol=1e-9, atol=1e-9)
    # where two primitives' surfaces meet within rounding, either id is right
    ambiguous = np.zeros(seg.shape, dtype=bool)
    if len(prims):
        rays, origin = CAMERA.ray_directions(), np.asarray(CAMERA.position_m)
        ts = np.stack([analytic.hit_distances_reference(origin, rays, *p) for p in prims]).reshape(len(prims), *seg.shape)
        ambiguous = (np.abs(ts - np.where(np.isfinite(want_depth), want_depth, np.nan)) < 1e-9).sum(axis=0) > 1
    finite = np.isfinite(want_depth) & ~ambiguous
    np.testing.assert_array_equal(seg[finite], want_seg[finite])


def test_frames_from_quaternions_match_the_reference_and_are_rotations():
    rng = np.random.default_rng(0)
    q = rng.normal(size=(50, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    frames = analytic.frames_from_quaternions(q)
    np.testing.assert_allclose(frames, analytic.frames_from_quaternions_reference(q), atol=1e-15)
    np.testing.assert_allclose(frames @ frames.transpose(0, 2, 1), np.broadcast_to(np.eye(3), frames.shape), atol=1e-12)
    np.testing.assert_allclose(np.linalg.det(frames), 1.0, atol=1e-12)


def test_a_sphere_straight_ahead_has_its_z_depth_and_segmentation():
    cam = PinholeCamera((0.0, 0.0, 2.0), (0.0, 0.0, 0.0), (0.0, 1.0, 0.0), 60.0, 32, 32, 0.1, 5.0)
    renderer = analytic.AnalyticRenderer(cam, 4.0)
    depth, seg = renderer.render(
        np.array([analytic.SPHERE]), np.array([7]), np.array([[0.0, 0.0, 0.5]]), np.eye(3)[None], np.array([[0.2, 0, 0]])
    )
    # the pixel sampling the optical axis (x = 0: col W / 2; y = 0: row H / 2 - 1) sees the top
    assert depth[15, 16] == pytest.approx(2.0 - 0.7, abs=1e-12) and seg[15, 16] == 7
    assert seg[0, 0] == -1 and depth[0, 0] == np.inf
    # z-depth, not range: a point off the axis at the same height has the same depth
    _, seg_far = analytic.AnalyticRenderer(cam, 1.2).render(
        np.array([analytic.SPHERE]), np.array([7]), np.array([[0.0, 0.0, 0.5]]), np.eye(3)[None], np.array([[0.2, 0, 0]])
    )
    assert seg_far[15, 16] == 7  # beyond max_range_m: no depth, but the id stays (as getCameraImage)


def test_bad_renderer_and_range_are_refused_with_the_value():
    sim = PhysicsClient(0.001, 9.81, 10)
    try:
        with pytest.raises(ValueError, match="'mesh'"):
            DepthCamera(sim, EnvConfig().perception.cameras[0], "mesh")
    finally:
        sim.close()
    with pytest.raises(ValueError, match="6.0"):
        analytic.AnalyticRenderer(CAMERA, 6.0)
    with pytest.raises(ConfigError, match="renderer"):
        gym.make("SoftArmHRC-v0", config={"perception": {"renderer": "opengl"}})


def test_the_sim_records_static_bodies_and_poses_for_the_scene():
    sim = PhysicsClient(0.001, 9.81, 10)
    try:
        assert sim.primitive_scene().bodies.tolist() == [sim.floor_id]
        ball = sim.create_static_body(Primitive("sphere", radius_m=0.1), (0.1, 0.2, 0.3), (1, 1, 1, 1), 1e4, 10.0, 0.5)
        sim.set_base_pose(ball, [0.4, 0.5, 0.6], [0.0, 0.0, 0.0, 1.0])
        with sim.floor_hidden():
            scene = sim.primitive_scene()
            assert scene.bodies.tolist() == [ball] and scene.centres_m.tolist() == [[0.4, 0.5, 0.6]]
        assert sim.primitive_scene().bodies.tolist() == [ball, sim.floor_id]
        sim.remove_body(ball)
        assert sim.primitive_scene().bodies.tolist() == [sim.floor_id]
        # a body removed through the client directly is forgotten too, also if its id is reused
        ball = sim.create_static_body(Primitive("sphere", radius_m=0.1), (0.1, 0.2, 0.3), (1, 1, 1, 1), 1e4, 10.0, 0.5)
        assert sim.primitive_scene().bodies.tolist() == [ball, sim.floor_id]
        sim.client.removeBody(ball)
        assert sim.primitive_scene().bodies.tolist() == [sim.floor_id]
        box = sim.create_static_body(
            Primitive("box", half_extents_m=(0.1, 0.1, 0.1)), (0.0, 0.0, 1.0), (1, 1, 1, 1), 1e4, 10, 0.5
        )
        scene = sim.primitive_scene()
        assert scene.bodies.tolist() == [box, sim.floor_id] and scene.kinds[0] == analytic.BOX
    finally:
        sim.close()


def test_a_static_body_posed_where_it_is_is_left_alone():
    sim = PhysicsClient(0.001, 9.81, 10)
    try:
        ball = sim.create_static_body(Primitive("sphere", radius_m=0.1), (0.1, 0.2, 0.3), (1, 1, 1, 1), 1e4, 10.0, 0.5)
        calls = []
        reset = sim._reset_base
        sim._reset_base = lambda *args: (calls.append(args), reset(*args))
        pose = ([0.4, 0.5, 0.6], [0.0, 0.0, 0.0, 1.0])
        sim.set_base_pose(ball, *pose)
        scene = sim.primitive_scene()
        sim.set_base_pose(ball, [0.4, 0.5, 0.6], [0.0, 0.0, 0.0, 1.0])  # the same pose again
        assert len(calls) == 1 and sim.primitive_scene() is scene  # no pybullet call, the scene kept
        sim.set_base_pose(ball, [0.4, 0.5, 0.7], [0.0, 0.0, 0.0, 1.0])
        assert len(calls) == 2 and sim.primitive_scene().centres_m[0].tolist() == [0.4, 0.5, 0.7]
        position, _ = sim.client.getBasePositionAndOrientation(ball)
        assert np.allclose(position, [0.4, 0.5, 0.7])
    finally:
        sim.close()


def test_the_env_uses_the_configured_renderer():
    for name in ("analytic", "tiny_renderer"):
        env = gym.make("SoftArmHRC-v0", config={"perception": {"renderer": name}})
        try:
            assert all(c.renderer == name for c in env.unwrapped.perception.cameras)
        finally:
            env.close()


@pytest.fixture(scope="module")
def random_scenes():
    env = gym.make("SoftArmHRC-v0", config={"people": {"scenario": "random"}})
    yield env
    env.close()


def test_analytic_frames_agree_with_tiny_renderer_off_silhouettes(random_scenes):
    """Over a few random scenes (people drawn, the arm at its start and after some steps),
    both cameras, with and without the floor: >= 99.5 % of the pixels off silhouettes have
    the same class (nothing / person / arm / other), and >= 99 % of those seeing a surface
    the same depth within 1 cm (TinyRenderer draws tessellated meshes); >= 99 % of all
    pixels have the same class."""
    env = random_scenes
    base = env.unwrapped
    kin, arm_id = base.robot.kinematics, base.robot.body.body_id
    pairs = [(DepthCamera(base.sim, c), DepthCamera(base.sim, c, "analytic", kin)) for c in base.config.perception.cameras]
    n_all = n_interior = agree_all = agree_interior = n_depth = close = person_pixels = 0
    for seed in range(4):
        env.reset(seed=seed)
        for _ in range(20 * seed):
            env.step(np.zeros(env.action_space.shape))
        people = base.people.body_ids
        for floor in (True, False):
            with contextlib.nullcontext() if floor else base.sim.floor_hidden():
                for tiny, ana in pairs:
                    d_t, s_t = tiny.render()
                    d_a, s_a = ana.render(arm_id, base.robot.q)
                    kinds, _, centres, frames, dims = ana.scene_primitives(arm_id, base.robot.q)
                    _, primitive = ana._analytic.render(kinds, np.arange(len(kinds)), centres, frames, dims)
                    interior = ~analytic.silhouette_edges([s_t, s_a, primitive])

                    def cls(seg):
                        return np.where(np.isin(seg, people), 1, np.where(seg == arm_id, 2, np.where(seg < 0, 0, 3)))

                    same = cls(s_t) == cls(s_a)
                    n_all, agree_all = n_all + same.size, agree_all + same.sum()
                    n_interior, agree_interior = n_interior + interior.sum(), agree_interior + (same & interior).sum()
                    both = interior & same & np.isfinite(d_t) & np.isfinite(d_a)
                    n_depth += both.sum()
                    close += (np.abs(d_t[both] - d_a[both]) <= 0.01).sum()
                    person_pixels += (both & (cls(s_t) == 1)).sum()
    assert person_pixels > 50 and n_depth > 1000  # people and surfaces were seen
    assert agree_all / n_all >= 0.99
    assert agree_interior / n_interior >= 0.995
    assert close / n_depth >= 0.99


@settings(max_examples=50, deadline=None)
@given(st.integers(0, 4), st.integers(0, 5), st.integers(0, 2**32 - 1), st.booleans())
def test_scene_arrays_match_their_reference(n_seg, n, seed, zero_length):
    rng = np.random.default_rng(seed)
    p0 = rng.normal(size=(n_seg, 3))
    p1 = p0.copy() if zero_length else rng.normal(size=(n_seg, 3))
    seg_kinds = rng.choice([analytic.CAPSULE, analytic.CYLINDER], size=n_seg).astype(np.int64)
    quats = rng.normal(size=(n, 4))
    quats /= np.linalg.norm(quats, axis=1, keepdims=True)
    args = (
        seg_kinds,
        5,
        p0,
        p1,
        rng.uniform(0.01, 0.1, n_seg),
        rng.integers(0, 4, n).astype(np.int64),
        rng.integers(0, 9, n).astype(np.int64),
        rng.normal(size=(n, 3)),
        quats,
        rng.uniform(0.01, 0.3, (n, 3)),
    )
    for got, want in zip(analytic.scene_arrays(*args), analytic.scene_arrays_reference(*args)):
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-15)
