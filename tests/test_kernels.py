"""The compiled loops (softarm_env/*/kernels.py) against their plain definitions. That they
give the same bits as the numpy they replaced is checked by the reference episodes
(test_structure.py); here: that they compute the right thing, and that the tables read in
place of casts give the casts' own bits."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from softarm_env.perception import kernels
from softarm_env.perception.camera_model import PinholeCamera
from softarm_env.perception.raycast import ray_capsule_interval
from softarm_env.perception.visibility import camera_sphere_exit, clear_until_m, dilate_min, ray_sphere_exit

CAMERA = PinholeCamera((1.5, 0.0, 1.0), (0.0, 0.0, 0.5), (0.0, 0.0, 1.0), 60.0, 16, 12, 0.05, 5.0)

values = st.one_of(st.floats(-10, 10), st.just(np.inf), st.just(np.nan))


@settings(max_examples=60, deadline=None)
@given(arrays(np.float64, st.tuples(st.integers(1, 7), st.integers(1, 7)), elements=values))
def test_min_filter_is_the_3x3_minimum_with_nan_spreading(u):
    out = dilate_min(u)
    h, w = u.shape
    for r in range(h):
        for c in range(w):
            window = u[max(r - 1, 0) : r + 2, max(c - 1, 0) : c + 2]
            expected = np.nan if np.isnan(window).any() else window.min()
            assert np.array_equal(out[r, c], expected, equal_nan=True)


def test_clear_until_fills_a_dropped_pixel_from_its_valid_neighbours():
    depth = np.array([[1.0, 2.0, 3.0], [np.nan, np.nan, 0.5], [np.nan, 4.0, np.inf]])
    person = np.array([[False, True, False], [False, False, False], [False, False, False]])
    arm = np.zeros((3, 3), dtype=bool)
    out = clear_until_m(depth, person, arm, np.full((3, 3), -np.inf), "neighbours")
    # seen person: its depth; background and no return: the whole ray
    assert out[0, 1] == 2.0 and out[0, 0] == np.inf and out[2, 2] == np.inf
    # the dropped (1, 1) sees the person at 2.0 next to it; (1, 0) too; (2, 0) only inf-valued
    # neighbours and other dropped ones
    assert out[1, 1] == 2.0 and out[1, 0] == 2.0 and out[2, 0] == np.inf
    assert np.all(clear_until_m(depth, person, arm, np.full((3, 3), -np.inf), "unknown")[np.isnan(depth)] == 0.0)


def test_clear_until_behind_the_arm_is_its_far_side_or_nothing():
    depth = np.array([[1.0, np.nan, 1.5]])
    arm = np.array([[True, True, True]])
    back = np.array([[1.2, -np.inf, -np.inf]])
    out = clear_until_m(depth, np.zeros((1, 3), dtype=bool), arm, back)
    assert out.tolist() == [[1.2, 0.0, 1.5]]  # far side; dropped without one: unseen; else its depth
    lone = clear_until_m(
        np.array([[np.nan]]), np.zeros((1, 1), dtype=bool), np.zeros((1, 1), dtype=bool), np.array([[-np.inf]])
    )
    assert lone[0, 0] == 0.0  # no valid neighbour: unknown from the camera on


@settings(max_examples=40, deadline=None)
@given(st.floats(0.01, 0.2), st.floats(-1, 1), st.floats(-1, 1), st.floats(-1, 1))
def test_capsule_gap_is_distance_to_the_segment_less_the_radius(radius, x, y, z):
    p0, p1 = np.array([[0.0, 0.0, 0.0]]), np.array([[0.0, 0.0, 0.5]])
    point = np.array([[x, y, z]])
    along = np.clip(z, 0.0, 0.5)
    expected = np.linalg.norm(point[0] - np.array([0.0, 0.0, along])) - radius
    assert kernels.capsule_gaps_m(p0, p1, np.array([radius]), point)[0] == pytest.approx(expected, abs=1e-12)
    assert kernels.min_capsule_gap_m(p0, p1, np.array([radius]), np.empty((0, 3))) == np.inf


def test_ray_through_a_capsule_enters_and_leaves_at_its_surface():
    dirs = np.array([[1.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    origin = np.array([-1.0, 0.0, 0.0])
    # capsule along y through the origin, radius 0.1: ray 0 crosses the cylinder, ray 1 (shifted
    # by the origin below) hits an end sphere, ray 3 runs along the axis, through both caps
    p0, p1 = np.array([[0.0, -0.3, 0.0]]), np.array([[0.0, 0.3, 0.0]])
    f, b = ray_capsule_interval(origin, dirs[:1], p0, p1, 0.1)
    assert (f[0, 0], b[0, 0]) == pytest.approx((0.9, 1.1))
    f, b = ray_capsule_interval(np.array([-1.0, 0.35, 0.0]), dirs[:1], p0, p1, 0.1)
    half = np.sqrt(0.1**2 - 0.05**2)
    assert (f[0, 0], b[0, 0]) == pytest.approx((1.0 - half, 1.0 + half))
    f, b = ray_capsule_interval(np.array([0.0, -1.0, 0.0]), dirs[3:], p0, p1, 0.1)
    assert (f[0, 0], b[0, 0]) == pytest.approx((0.6, 1.4))
    f, b = ray_capsule_interval(origin + np.array([0.0, 0.0, 0.2]), dirs[:1], p0, p1, 0.1)
    assert f[0, 0] == np.inf and b[0, 0] == -np.inf  # misses


def test_pixel_of_a_pixel_ray_is_that_pixel():
    rays = CAMERA.ray_directions()
    points = np.asarray(CAMERA.position_m) + 2.0 * rays
    depth, pix = CAMERA.pixel_of(points)
    assert np.array_equal(pix, np.arange(CAMERA.n_pixels))
    assert depth == pytest.approx(np.full(CAMERA.n_pixels, 2.0))
    behind, outside = np.asarray(CAMERA.position_m) - rays[:1], np.asarray(CAMERA.position_m) + 2.0 * (rays[:1] * [1, 9, 9])
    assert CAMERA.pixel_of(np.concatenate([behind, outside]))[1].tolist() == [-1, -1]


def test_tables_read_for_a_cast_give_the_cast_bits():
    """The sphere exits and the fixed parts' sides are read from per-pixel tables; for any
    subset of pixels they must be the bits of casting those pixels themselves."""
    from softarm_env.config import EnvConfig
    from softarm_env.perception.depth_table import arm_sides_m
    from softarm_env.robot import ArmKinematics
    from softarm_env.sensors.camera import pinhole_from_config

    kin = ArmKinematics(EnvConfig().arm)
    camera = pinhole_from_config(EnvConfig().perception.cameras[0])
    centre, radius = kin.reach_sphere()
    fixed = arm_sides_m(kin, camera, np.zeros(3), 0.0, moving=False)
    rng = np.random.default_rng(0)
    for size in (1, 2, 3, 40, 700):
        rays = np.sort(rng.choice(camera.n_pixels, size, replace=False))
        cast = ray_sphere_exit(np.asarray(camera.position_m), camera.ray_directions()[rays], centre, radius)
        assert camera_sphere_exit(camera, centre, radius, rays).tobytes() == cast.tobytes()
        q = rng.uniform(kin.lower_limit_rad, kin.upper_limit_rad)
        direct = arm_sides_m(kin, camera, q, pixels=rays)
        read = arm_sides_m(kin, camera, q, pixels=rays, fixed_sides_m=fixed)
        assert all(a.tobytes() == b.tobytes() for a, b in zip(direct, read))


def test_c_force_sums_are_numpy_sums():
    from softarm_env.control import kernels as ck

    rng = np.random.default_rng(1)
    for k in (1, 7, 8, 9, 130, 1000):
        q, cells = rng.normal(size=3), rng.normal(size=(k, 3))
        d = np.linalg.norm(q - cells, axis=1)
        direction, mean_d = ck.mean_direction_and_distance(q, cells)
        assert mean_d == d.mean() and ck.mean_distance(q, cells) == d.mean()
        assert direction.tobytes() == ((q - cells) / d[:, None]).mean(axis=0).tobytes()
        assert np.array_equal(ck.cells_near(q, cells, 1.0), cells[d < 1.0])
    # only the cells within the radius count; none: zeros
    q = np.zeros(3)
    far = np.array([[2.0, 0.0, 0.0]])
    assert ck.influence_sum(q, far, 0.5, 0.01, 1 / 0.25, False).tolist() == [0.0, 0.0, 0.0]
    near = np.array([[0.2, 0.0, 0.0], [-0.2, 0.0, 0.0]])
    signed = ck.influence_sum(q, near, 0.5, 0.01, 1 / 0.25, False)
    unsigned = ck.influence_sum(q, near, 0.5, 0.01, 1 / 0.25, True)
    assert signed[0] == pytest.approx(0.0) and unsigned[0] == pytest.approx(2 * (1 / 0.04 - 4.0))


def test_person_pose_kernel_keeps_the_arm_lengths_and_points_parts_along_them():
    """Horizontal reaches. For reaches up or down the people model's elbow offset,
    (0, 0, -1) - u_z u, is not perpendicular to the reach u and the limbs' lengths drift: a
    known flaw of the model, kept so that episodes stay as they were recorded."""
    from softarm_env.world.pose_kernels import PART_ORDER, person_part_poses, quat_z_to_rows

    rng = np.random.default_rng(2)
    shoulder = np.tile([0.5, 0.6, 1.3], (50, 1))
    wrist = shoulder + rng.normal(scale=0.6, size=(50, 3)) * [1.0, 1.0, 0.0]  # some beyond reach
    facing = -shoulder[:, :2] / np.linalg.norm(shoulder[:, :2], axis=1, keepdims=True)
    half = np.arctan2(facing[:, 1], facing[:, 0]) / 2
    upper, fore = 0.28, 0.26
    pos, quat = person_part_poses(
        shoulder,
        wrist,
        facing,
        np.sin(half),
        np.cos(half),
        upper,
        fore,
        upper**2,
        upper**2 - fore**2,
        0.1,
        0.3,
        0.1,
        0.05,
        0.45,
    )
    upper_mid, fore_mid = pos[:, PART_ORDER.index("upper_arm")], pos[:, PART_ORDER.index("forearm")]
    elbow = 2 * upper_mid - shoulder
    hand = 2 * fore_mid - elbow
    np.testing.assert_allclose(np.linalg.norm(elbow - shoulder, axis=1), upper, atol=1e-9)
    assert np.all(np.linalg.norm(hand - elbow, axis=1) <= fore + 1e-9)
    # each limb's quaternion turns the local z axis onto the limb
    for name, a, b in (("upper_arm", shoulder, elbow), ("forearm", elbow, hand)):
        q = quat[:, PART_ORDER.index(name)]
        x, y, z, w = q.T
        z_axis = np.stack([2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)], axis=1)
        direction = (b - a) / np.linalg.norm(b - a, axis=1, keepdims=True)
        np.testing.assert_allclose(z_axis, direction, atol=1e-9)
    assert quat_z_to_rows(np.array([[0.0, 0.0, -1.0]])).tolist() == [[1.0, 0.0, 0.0, 0.0]]  # half-turn


def test_camera_kernels():
    from softarm_env.sensors.kernels import metric_depth, noisy_depth, segment_masks

    z = np.array([[0.0, 0.5, 1.0]])
    near, far = 0.1, 5.0
    depth = metric_depth(z, far * near, far - near, far, 4.0)
    assert depth[0, 0] == pytest.approx(near) and depth[0, 2] == np.inf
    assert depth[0, 1] == pytest.approx(far * near / (far - (far - near) * 0.5))
    assert metric_depth(np.array([[0.99]]), far * near, far - near, far, 1.0)[0, 0] == np.inf  # beyond range
    person, arm = segment_masks(np.array([[3, 5, -1, 7]]), np.array([5, 7]), 3)
    assert person.tolist() == [[False, True, False, True]] and arm.tolist() == [[True, False, False, False]]
    rng = np.random.default_rng(3)
    flat = np.full((200, 200), 2.0)
    noisy = noisy_depth(flat, rng.standard_normal(flat.shape), rng.random(flat.shape), 0.01, 0.002, 4.0, 0.1)
    dropped = np.isnan(noisy)
    assert 0.08 < dropped.mean() < 0.12
    assert np.std(noisy[~dropped]) == pytest.approx(0.01 + 0.002 * 4.0, rel=0.05)
    assert noisy_depth(np.array([[np.inf, 3.99]]), np.array([[0.0, 10.0]]), np.ones((1, 2)), 0.01, 0.0, 4.0, 0.0).tolist() == [
        [np.inf, np.inf]
    ]  # no return stays none; noise beyond range is none


def test_query_of_cells_outside_the_grid_is_refused():
    from softarm_env.perception import CObstacleMap, CSpaceGrid
    from softarm_env.perception.depth_table import ManipulatorDepthTable

    grid = CSpaceGrid(np.zeros(3), np.ones(3), np.full(3, 0.5))  # 27 cells
    n, p = grid.n_cells, CAMERA.n_pixels
    empty = ManipulatorDepthTable(
        CAMERA,
        grid,
        np.zeros(n + 1, np.int64),
        np.empty(0, np.uint16),
        np.empty(0, np.uint16),
        np.empty(0, np.uint16),
        np.ones(n, bool),
        np.zeros(p + 1, np.int64),
        np.empty(0, np.uint32),
        np.empty(0, np.uint16),
    )
    cmap = CObstacleMap([empty], 0.05)
    cmap.set_frames([np.full(p, 1.0)])
    assert cmap.query_cells(np.array([0, 26])).in_obstacle.tolist() == [False, False]
    with pytest.raises(IndexError, match="27"):
        cmap.query_cells(np.array([3, 27]))
    with pytest.raises(IndexError, match=r"\[-1\]"):
        cmap.query_cells(np.array([-1]))


def test_membership_and_d_min_memos_over_a_small_table():
    # two cells: cell 0 covers pixels 0 and 1 (far sides 1.000 and 2.000 m, near 0.9 and 1.9);
    # cell 1 covers nothing
    offsets, pixel = np.array([0, 2, 2]), np.array([0, 1], dtype=np.uint16)
    front, back = np.array([900, 1900], dtype=np.uint16), np.array([1000, 2000], dtype=np.uint16)
    frame = np.array([np.inf, 2.03], dtype=np.float32)
    memo = np.full(2, -1, dtype=np.int8)
    kernels.fill_membership(offsets, pixel, back, frame - np.float32(0.05), np.array([0, 1]), memo)
    assert memo.tolist() == [1, 0]  # 2.000 >= 2.03 - 0.05
    kernels.fill_membership(offsets, pixel, back, frame - np.float32(0.01), np.array([0]), memo)
    assert memo.tolist() == [1, 0]  # memoised: not recomputed
    d = np.full(2, np.nan)
    kernels.fill_d_min(offsets, pixel, front, frame, np.array([0, 1]), d)
    assert d[0] == pytest.approx(0.13, abs=1e-6) and d[1] == np.inf
    # fusion: a camera that sees the whole arm and says free takes the cell out
    both = np.array([[1, 0], [0, 0]], dtype=np.int8)
    full_view = np.array([[True, True], [False, True]])
    assert kernels.combined_membership(both, full_view, np.zeros(2, bool), np.array([0, 1])).tolist() == [True, False]
    assert kernels.combined_membership(both, full_view, np.array([True, False]), np.array([0])).tolist() == [False]
    dm = np.array([[0.1, 0.5], [0.3, 0.2]])
    assert kernels.combined_d_min(dm, full_view, np.zeros(2, bool), np.array([0, 1])).tolist() == [0.1, 0.5]
    assert kernels.combined_d_min(dm, np.zeros((2, 2), bool), np.zeros(2, bool), np.array([0])).tolist() == [0.1]


def test_cell_sides_combine_a_cells_arm_with_the_floor_maps():
    from softarm_env.config import EnvConfig
    from softarm_env.perception import CSpaceGrid
    from softarm_env.perception.depth_table import build_table
    from softarm_env.perception.kernels import cell_sides_m
    from softarm_env.robot import ArmKinematics

    kin = ArmKinematics(EnvConfig().arm)
    camera = PinholeCamera((2.0, 0.0, 1.5), (0.0, 0.0, 0.5), (0.0, 0.0, 1.0), 60.0, 16, 12, 0.05, 5.0)
    grid = CSpaceGrid(kin.lower_limit_rad, kin.upper_limit_rad, np.full(3, 0.8))
    table = build_table(kin, camera, grid, 0.02, progress=False)
    rng = np.random.default_rng(4)
    near_floor, far_floor = rng.uniform(1, 3, camera.n_pixels), rng.uniform(1, 3, camera.n_pixels)
    for cell in rng.choice(grid.n_cells, 10, replace=False):
        near, far = cell_sides_m(
            table.cell_offsets, table.pixel, table.front_mm, table.back_mm, int(cell), near_floor, far_floor
        )
        assert np.array_equal(near, np.minimum(table.near_side_m(cell), near_floor))
        assert np.array_equal(far, np.maximum(table.far_side_m(cell), far_floor))
