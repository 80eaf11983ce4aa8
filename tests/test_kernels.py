"""The compiled perception loops (softarm_env/perception/kernels.py) against their plain
definitions. That they give the same bits as the numpy they replaced is checked by the
reference episodes (test_structure.py); here: that they compute the right thing."""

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
            window = u[max(r - 1, 0):r + 2, max(c - 1, 0):c + 2]
            expected = np.nan if np.isnan(window).any() else window.min()
            assert np.array_equal(out[r, c], expected, equal_nan=True)


def test_clear_until_fills_a_dropped_pixel_from_its_valid_neighbours():
    depth = np.array([[1.0, 2.0, 3.0],
                      [np.nan, np.nan, 0.5],
                      [np.nan, 4.0, np.inf]])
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
    assert out.tolist() == [[1.2, 0.0, 1.5]]   # far side; dropped without one: unseen; else its depth
    lone = clear_until_m(np.array([[np.nan]]), np.zeros((1, 1), dtype=bool), np.zeros((1, 1), dtype=bool),
                         np.array([[-np.inf]]))
    assert lone[0, 0] == 0.0   # no valid neighbour: unknown from the camera on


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
    assert f[0, 0] == np.inf and b[0, 0] == -np.inf   # misses


def test_pixel_of_a_pixel_ray_is_that_pixel():
    rays = CAMERA.ray_directions()
    points = np.asarray(CAMERA.position_m) + 2.0 * rays
    depth, pix = CAMERA.pixel_of(points)
    assert np.array_equal(pix, np.arange(CAMERA.n_pixels))
    assert depth == pytest.approx(np.full(CAMERA.n_pixels, 2.0))
    behind, outside = np.asarray(CAMERA.position_m) - rays[:1], np.asarray(CAMERA.position_m) + 2.0 * (rays[:1] * [1, 9, 9])
    assert CAMERA.pixel_of(np.concatenate([behind, outside]))[1].tolist() == [-1, -1]


def test_sphere_exit_table_gives_each_ray_its_own_value():
    centre, radius = np.array([0.0, 0.0, 0.5]), 0.8
    every = ray_sphere_exit(np.asarray(CAMERA.position_m), CAMERA.ray_directions(), centre, radius)
    for rays in (np.array([5]), np.array([0, 7, 100]), np.arange(CAMERA.n_pixels)):
        np.testing.assert_allclose(camera_sphere_exit(CAMERA, centre, radius, rays), every[rays], rtol=0, atol=1e-12)


def test_membership_and_d_min_memos_over_a_small_table():
    # two cells: cell 0 covers pixels 0 and 1 (far sides 1.000 and 2.000 m, near 0.9 and 1.9);
    # cell 1 covers nothing
    offsets, pixel = np.array([0, 2, 2]), np.array([0, 1], dtype=np.uint16)
    front, back = np.array([900, 1900], dtype=np.uint16), np.array([1000, 2000], dtype=np.uint16)
    frame = np.array([np.inf, 2.03], dtype=np.float32)
    memo = np.full(2, -1, dtype=np.int8)
    kernels.fill_membership(offsets, pixel, back, frame - np.float32(0.05), np.array([0, 1]), memo)
    assert memo.tolist() == [1, 0]           # 2.000 >= 2.03 - 0.05
    kernels.fill_membership(offsets, pixel, back, frame - np.float32(0.01), np.array([0]), memo)
    assert memo.tolist() == [1, 0]           # memoised: not recomputed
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
