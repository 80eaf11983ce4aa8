"""The depth camera's compiled per-pixel loops (softarm_env/sensors/kernels.py) against
their numpy references, on random inputs with the edge cases (z = 0 and 1, +inf, NaN-free
noise, ids absent or repeated)."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from softarm_env.sensors import kernels

shapes = st.tuples(st.integers(1, 6), st.integers(1, 6))


@settings(max_examples=80, deadline=None)
@given(
    arrays(np.float64, shapes, elements=st.one_of(st.floats(0.0, 1.0), st.sampled_from([0.0, 1.0, 0.999999]))),
    st.floats(0.01, 1.0),
    st.floats(1.5, 60.0),
    st.floats(0.1, 1.0),
)
def test_metric_depth_matches_its_reference(z, near_m, far_m, range_fraction):
    max_range_m = near_m + range_fraction * (far_m - near_m)
    args = (far_m * near_m, far_m - near_m, far_m, max_range_m)
    got = kernels.metric_depth(z, *args)
    np.testing.assert_allclose(got, kernels.metric_depth_reference(z, *args), rtol=1e-14)
    assert np.all(got[z >= 1.0] == np.inf) and np.all((got >= near_m * (1 - 1e-12)) | np.isinf(got))


@settings(max_examples=80, deadline=None)
@given(
    arrays(np.int64, shapes, elements=st.integers(-1, 8)),
    arrays(np.int64, st.integers(0, 4), elements=st.integers(-1, 8)),
    st.integers(-1, 8),
)
def test_segment_masks_match_their_reference(seg, people, arm_id):
    person, arm = kernels.segment_masks(seg, people, arm_id)
    want_person, want_arm = kernels.segment_masks_reference(seg, people, arm_id)
    np.testing.assert_array_equal(person, want_person)
    np.testing.assert_array_equal(arm, want_arm)


depths = st.one_of(st.floats(0.05, 8.0), st.just(np.inf))


@settings(max_examples=80, deadline=None)
@given(
    arrays(np.float64, shapes, elements=depths),
    st.integers(0, 2**32 - 1),
    st.floats(0.0, 0.05),
    st.floats(0.0, 0.02),
    st.floats(0.5, 6.0),
    st.floats(0.0, 1.0),
)
def test_noisy_depth_matches_its_reference(depth, seed, base_m, per_m2, max_range_m, dropout):
    rng = np.random.default_rng(seed)
    normal, uniform = rng.standard_normal(depth.shape), rng.random(depth.shape)
    args = (normal, uniform, base_m, per_m2, max_range_m, dropout)
    got = kernels.noisy_depth(depth, *args)
    want = kernels.noisy_depth_reference(depth, *args)
    np.testing.assert_allclose(got, want, rtol=1e-14)
    assert np.array_equal(np.isnan(got), uniform < dropout)
    assert np.all(np.isinf(got[np.isinf(depth) & (uniform >= dropout)]))


def test_dropout_pixels_are_independent_bernoulli_draws():
    import pytest

    from softarm_env.sensors.camera import dropout_pixels

    rng = np.random.default_rng(0)
    n, p, trials = 40, 0.3, 4000
    hits = np.zeros((trials, n), dtype=bool)
    for k in range(trials):
        index = dropout_pixels(rng, n, p)
        assert np.all(np.diff(index) > 0) and (index.size == 0 or (index[0] >= 0 and index[-1] < n))
        hits[k, index] = True
    np.testing.assert_allclose(hits.mean(axis=0), p, atol=0.035)  # each pixel: p
    counts = hits.sum(axis=1)
    assert counts.var() == pytest.approx(n * p * (1 - p), rel=0.1)  # binomial, not fixed
    assert np.mean(hits[:, 0] & hits[:, 1]) == pytest.approx(p * p, abs=0.02)  # neighbours independent
    assert dropout_pixels(rng, n, 0.0).size == 0 and dropout_pixels(rng, n, 1.0).tolist() == list(range(n))
    a, b = dropout_pixels(np.random.default_rng(5), 3072, 0.005), dropout_pixels(np.random.default_rng(5), 3072, 0.005)
    np.testing.assert_array_equal(a, b)
    with pytest.raises(ValueError, match="1.5"):
        dropout_pixels(rng, n, 1.5)
