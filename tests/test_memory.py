"""The reachability memory (perception/memory.py) and the interval C-obstacle test: compiled
loops against their numpy references, the memory never calls free a point a person at
v_max could have reached, and the rules switched off give the old maps."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from softarm_env.config import ConfigError, EnvConfig, load_config
from softarm_env.perception import CSpaceGrid
from softarm_env.perception.cobstacle import CObstacleMap
from softarm_env.perception.depth_table import build_table
from softarm_env.perception.kernels import capsule_gaps_m
from softarm_env.perception.memory import ReachabilityMemory, box_steps
from softarm_env.perception.memory_kernels import (
    erode_box,
    erode_box_bits,
    erode_box_reference,
    erode_box_runs,
    erode_rows,
    fill_membership_intervals,
    frame_maps,
    frame_maps_reference,
    membership_intervals_reference,
    pack_rows,
    unpack_rows,
    voxels_hold,
    voxels_hold_reference,
    voxels_inside_capsules,
    voxels_inside_capsules_reference,
    voxels_seen_free,
    voxels_seen_free_one,
    voxels_seen_free_one_reference,
    voxels_seen_free_reference,
)
from softarm_env.robot import ArmKinematics
from softarm_env.sensors.camera import pinhole_from_config

FRAME_S = 1.0 / 30.0
USE_FOR_S = 2 * FRAME_S  # one frame of latency, then one period in use


@settings(max_examples=60, deadline=None)
@given(
    shape=st.tuples(st.integers(1, 9), st.integers(1, 9), st.integers(1, 9)),
    k=st.integers(0, 4),
    p_free=st.floats(0.5, 1.0),
    seed=st.integers(0, 2**31),
)
def test_erode_box_matches_reference(shape, k, p_free, seed):
    free = np.random.default_rng(seed).random(shape) < p_free
    np.testing.assert_array_equal(erode_box(free, k), erode_box_reference(free, k))


@settings(max_examples=80, deadline=None)
@given(
    shape=st.tuples(st.integers(1, 40), st.integers(1, 40), st.sampled_from([1, 2, 7, 33, 63, 64, 65, 70])),
    k=st.integers(1, 8),
    p_free=st.floats(0.6, 1.0),
    seed=st.integers(0, 2**31),
)
def test_erode_box_paths_match_reference(shape, k, p_free, seed):
    """Both loops (packed words for rows of <= 64 voxels, window counts for any) and the
    dispatch, against scipy's minimum filter, up to the 33^3 grid of the default config."""
    free = np.random.default_rng(seed).random(shape) < p_free
    want = erode_box_reference(free, k)
    np.testing.assert_array_equal(erode_box(free, k), want)
    if 2 * k + 1 <= min(shape):
        np.testing.assert_array_equal(erode_box_runs(free, k), want)
        if shape[2] <= 64:
            np.testing.assert_array_equal(erode_box_bits(free, k), want)
            words = pack_rows(free)
            np.testing.assert_array_equal(unpack_rows(words, shape[2]), free)
            np.testing.assert_array_equal(unpack_rows(erode_rows(words, k), shape[2]), want)


@settings(max_examples=60, deadline=None)
@given(n_caps=st.integers(1, 4), seed=st.integers(0, 2**31), n=st.integers(1, 12), grow=st.floats(0.0, 0.3))
def test_voxels_inside_capsules_matches_reference(n_caps, seed, n, grow):
    rng = np.random.default_rng(seed)
    p0, p1 = rng.uniform(-0.5, 0.5, (n_caps, 3)), rng.uniform(-0.5, 0.5, (n_caps, 3))
    p1[0] = p0[0] if n_caps > 1 else p1[0]  # a zero-length capsule (a sphere) among them
    radius = rng.uniform(0.0, 0.1, n_caps)
    origin, voxel = rng.uniform(-0.4, -0.2, 3), 0.6 / n
    below = grow - rng.uniform(0.0, 0.05)
    got, want = np.zeros((n, n, n), bool), np.zeros((n, n, n), bool)
    voxels_inside_capsules(p0, p1, radius, origin, voxel, n, grow, below, got)
    voxels_inside_capsules_reference(p0, p1, radius, origin, voxel, n, grow, below, want)
    np.testing.assert_array_equal(got, want)


def _inside_capsules_before(mem, p0, p1, radius_m, grow_m):
    """ReachabilityMemory.inside_capsules as it was: every capsule at every voxel of the
    box of all (numpy centres, capsule_gaps_m)."""
    half_diag = 0.5 * np.sqrt(3.0) * mem.voxel_m
    out = np.zeros(mem.shape, dtype=bool)
    if grow_m <= half_diag - float(np.max(radius_m)):
        return out
    reach = float(np.max(radius_m)) + grow_m
    lo, hi = np.minimum(p0, p1).min(axis=0) - reach, np.maximum(p0, p1).max(axis=0) + reach
    n = mem.shape[0]
    i0 = np.clip(np.floor((lo - mem.origin_m) / mem.voxel_m).astype(int), 0, n)
    i1 = np.clip(np.ceil((hi - mem.origin_m) / mem.voxel_m).astype(int), 0, n)
    if np.any(i1 <= i0):
        return out
    block = np.indices(tuple(i1 - i0)).reshape(3, -1).T + i0
    centres = mem.origin_m + (block + 0.5) * mem.voxel_m
    b = block[capsule_gaps_m(p0, p1, radius_m, centres) < grow_m - half_diag]
    out[b[:, 0], b[:, 1], b[:, 2]] = True
    return out


@settings(max_examples=40, deadline=None)
@given(n_caps=st.integers(1, 4), seed=st.integers(0, 2**31), grow=st.floats(0.0, 0.2))
def test_inside_capsules_is_what_it_was(n_caps, seed, grow):
    """Each capsule over its own box of voxels gives the voxels of every capsule over the
    box of all, bit for bit (the same gaps)."""
    rng = np.random.default_rng(seed)
    mem = _memory()
    centre = np.array([0.0, 0.0, 0.3]) + rng.uniform(-1.2, 1.2, 3)  # near the grid, or across its edge
    p0 = centre + rng.uniform(-0.4, 0.4, (n_caps, 3))
    p1 = p0 + rng.uniform(-0.5, 0.5, (n_caps, 3)) * (rng.random((n_caps, 1)) < 0.8)
    radius = rng.uniform(0.0, 0.08, n_caps)
    np.testing.assert_array_equal(
        mem.inside_capsules(p0, p1, radius, grow), _inside_capsules_before(mem, p0, p1, radius, grow)
    )


def test_seen_free_by_is_seen_free_with_the_others_blind():
    """One camera's seen voxels: the same as seen_free given -inf maps for the others."""
    cams = [pinhole_from_config(c) for c in EnvConfig().perception.cameras]
    mem = ReachabilityMemory(cams, np.array([0.0, 0.0, 0.3]), 0.92, 0.05, 2.0, 0.05)
    rng = np.random.default_rng(3)
    for i, cam in enumerate(cams):
        clear = np.where(
            rng.random((cam.height_px, cam.width_px)) < 0.7, np.inf, rng.uniform(0.5, 3.0, (cam.height_px, cam.width_px))
        )
        maps = [np.full((c.height_px, c.width_px), -np.inf) for c in cams]
        maps[i] = clear
        np.testing.assert_array_equal(mem.seen_free_by(i, clear), mem.seen_free(maps))
        assert mem.seen_free_by(i, clear).any()


@settings(max_examples=60, deadline=None)
@given(n_cams=st.integers(1, 3), n=st.integers(0, 200), seed=st.integers(0, 2**31))
def test_voxels_seen_free_matches_reference(n_cams, n, seed):
    rng = np.random.default_rng(seed)
    clear = np.where(rng.random(50) < 0.2, np.inf, rng.random(50) * 3.0)
    pix = rng.integers(-1, 50, (n_cams, n))
    far = rng.random((n_cams, n)) * 3.0
    np.testing.assert_array_equal(voxels_seen_free(pix, far, clear), voxels_seen_free_reference(pix, far, clear))


@settings(max_examples=60, deadline=None)
@given(h=st.integers(1, 12), w=st.integers(1, 12), seed=st.integers(0, 2**31))
def test_frame_maps_matches_reference(h, w, seed):
    rng = np.random.default_rng(seed)
    depth = rng.uniform(0.2, 4.0, (h, w))
    kind = rng.random((h, w))
    depth[kind < 0.15] = np.inf
    depth[(kind >= 0.15) & (kind < 0.3)] = np.nan
    person, arm = rng.random((h, w)) < 0.3, rng.random((h, w)) < 0.3
    clear = np.where(rng.random((h, w)) < 0.5, np.inf, rng.uniform(0.0, 4.0, (h, w)))
    for got, want in zip(frame_maps(depth, person, arm, clear), frame_maps_reference(depth, person, arm, clear)):
        assert got.dtype == want.dtype
        np.testing.assert_array_equal(got, want)


@settings(max_examples=60, deadline=None)
@given(n=st.integers(0, 300), seed=st.integers(0, 2**31))
def test_voxels_seen_free_one_matches_reference_and_voxels_seen_free(n, seed):
    rng = np.random.default_rng(seed)
    clear = np.where(rng.random(50) < 0.2, np.inf, rng.random(50) * 3.0)
    clear[rng.random(50) < 0.05] = np.nan
    pix = rng.integers(-1, 50, n)
    far = rng.random(n) * 3.0
    padded, own = np.append(clear, -np.inf), np.where(pix >= 0, pix, 50)
    got = voxels_seen_free_one(own, far, padded)
    np.testing.assert_array_equal(got, voxels_seen_free_one_reference(own, far, padded))
    np.testing.assert_array_equal(got, voxels_seen_free(pix[None], far[None], clear))


@settings(max_examples=60, deadline=None)
@given(n=st.integers(1, 8), n_points=st.integers(0, 100), seed=st.integers(0, 2**31))
def test_voxels_hold_matches_reference(n, n_points, seed):
    rng = np.random.default_rng(seed)
    origin = rng.uniform(-1.0, 1.0, 3)
    flags = rng.random(n**3) < 0.5
    points = origin + rng.uniform(-0.1, 0.06 * n + 0.1, (n_points, 3))
    points[: n_points // 4] = origin + 0.05 * rng.integers(-1, n + 1, (n_points // 4, 3))  # on voxel faces
    np.testing.assert_array_equal(
        voxels_hold(points, origin, 0.05, n, flags), voxels_hold_reference(points, origin, 0.05, n, flags)
    )


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**31), n_cells=st.integers(1, 30))
def test_interval_membership_matches_reference(seed, n_cells):
    rng = np.random.default_rng(seed)
    counts = rng.integers(0, 6, n_cells)
    offsets = np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)
    e, p = int(offsets[-1]), 20
    pixel = rng.integers(0, p, e).astype(np.uint16)
    front = rng.integers(1000, 3000, e).astype(np.uint16)
    back = (front + rng.integers(0, 200, e)).astype(np.uint16)
    lo = (rng.random(p) * 2.0 + 1.0).astype(np.float32)
    hi = np.where(rng.random(p) < 0.3, np.inf, lo + 0.35).astype(np.float32)
    again = np.where(np.isfinite(hi), hi + rng.random(p), lo).astype(np.float32)
    cells = rng.permutation(n_cells).astype(np.int64)
    memo = np.full(n_cells, -1, dtype=np.int8)
    fill_membership_intervals(offsets, pixel, front, back, lo, hi, again, cells, memo)
    np.testing.assert_array_equal(
        memo[cells] == 1, membership_intervals_reference(offsets, pixel, front, back, lo, hi, again, cells)
    )


def test_box_steps_and_bad_values():
    assert box_steps(2.0, FRAME_S, 0.05) == 2  # 6.7 cm: two 5 cm voxels
    assert box_steps(2.0, 0.0, 0.05) == 0
    assert box_steps(2.0, 0.025, 0.05) == 1  # exactly one voxel
    with pytest.raises(ValueError, match="negative"):
        box_steps(2.0, -0.01, 0.05)
    cam = pinhole_from_config(EnvConfig().perception.cameras[0])
    with pytest.raises(ValueError, match="person_speed_m_per_s 0"):
        ReachabilityMemory([cam], np.zeros(3), 0.5, 0.05, 0.0, 0.05)
    mem = ReachabilityMemory([cam], np.zeros(3), 0.5, 0.05, 2.0, 0.05)
    with pytest.raises(ValueError, match="shape"):
        mem.advance(0.0, np.zeros((2, 2, 2), bool), USE_FOR_S)
    with pytest.raises(ValueError, match="2 clear maps for 1 cameras"):
        mem.update(0.0, [np.zeros((48, 64))] * 2, USE_FOR_S)


@pytest.mark.parametrize(
    ("key", "value"), [("person_speed_m_per_s", 0.0), ("person_speed_m_per_s", -2.0), ("body_thickness_m", 0.0)]
)
def test_config_rejects_non_positive_speed_and_thickness(key, value):
    with pytest.raises(ConfigError, match=key):
        load_config(None, {"perception": {key: value}})


def _memory() -> ReachabilityMemory:
    cam = pinhole_from_config(EnvConfig().perception.cameras[0])
    return ReachabilityMemory([cam], np.array([0.0, 0.0, 0.3]), 0.82, 0.05, 2.0, 0.05)


def _hand_points(centre: np.ndarray, radius_m: float) -> np.ndarray:
    """The hand, a ball: its centre and 98 points of its surface."""
    rng = np.random.default_rng(0)
    d = rng.standard_normal((98, 3))
    return np.vstack([centre, centre + radius_m * d / np.linalg.norm(d, axis=1, keepdims=True)])


def _run_hand_into_shadow(speed_m_per_s: float) -> tuple[int, int, int]:
    """A hand (a 5 cm ball) moving along +x at speed_m_per_s into a box the cameras stop
    seeing after 5 frames (the arm's shadow), in a world otherwise seen free. Returns the
    number of frames the memory called a point of the hand free at the frame's time, and
    until the frame is replaced, and how many shadow voxels it ever kept free."""
    mem = _memory()
    c = mem.centres_m
    shadow = (c[:, 0] > 0.0) & (c[:, 0] < 0.35) & (np.abs(c[:, 1]) < 0.2) & (c[:, 2] > 0.15) & (c[:, 2] < 0.55)
    radius, start = 0.05, np.array([-0.45, 0.0, 0.35])
    half = 0.5 * np.sqrt(3.0) * mem.voxel_m
    wrong_now = wrong_use = kept = 0
    for k in range(40):
        t = k * FRAME_S
        hand = start + np.array([speed_m_per_s * t, 0.0, 0.0])
        # truthful frames: voxels the hand touches are not seen free, nor the shadow after frame 5
        touched = np.linalg.norm(c - hand, axis=1) <= radius + half
        seen = ~touched & ~(shadow & (k >= 5))
        mem.advance(t, seen.reshape(mem.shape), USE_FOR_S)
        wrong_now += bool(mem.free_now(_hand_points(hand, radius)).any())
        later = [hand + np.array([speed_m_per_s * s, 0.0, 0.0]) for s in np.linspace(0.0, USE_FOR_S, 5)]
        wrong_use += bool(np.any([mem.free_until_use(_hand_points(h, radius)).any() for h in later]))
        kept = max(kept, int((mem.free.reshape(-1) & shadow).sum()))
    return wrong_now, wrong_use, kept


@pytest.mark.parametrize("fraction", [0.5, 0.9, 0.999])
def test_memory_never_frees_where_a_hand_at_v_max_could_be(fraction):
    wrong_now, wrong_use, kept = _run_hand_into_shadow(fraction * 2.0)
    assert wrong_now == 0 and wrong_use == 0
    assert kept > 0  # the shadow was remembered free where the hand could not yet be


def test_memory_test_catches_a_hand_faster_than_assumed():
    """The check above can fail: a hand at 2.5 v_max gets into space the memory calls free."""
    wrong_now, wrong_use, _ = _run_hand_into_shadow(5.0)
    assert wrong_use > 0


def test_an_enclosed_pocket_stays_free_and_an_open_one_erodes():
    """Unseen space enclosed by seen-free space stays free for good; unseen space next to
    unknown space is given up at v_max."""
    mem = _memory()
    c = mem.centres_m
    pocket = np.linalg.norm(c - np.array([0.0, 0.0, 0.3]), axis=1) < 0.2
    unknown = c[:, 0] > 0.45  # never seen
    for k in range(30):
        seen = ~unknown & ~(pocket & (k >= 1))
        mem.advance(k * FRAME_S, seen.reshape(mem.shape), USE_FOR_S)
    assert mem.free.reshape(-1)[pocket].all()
    near_unknown = ~unknown & (c[:, 0] > 0.35)
    assert mem.free.reshape(-1)[near_unknown].all()  # seen
    mem.advance(30 * FRAME_S, (~unknown & ~near_unknown).reshape(mem.shape), USE_FOR_S)
    # 10 cm of the newly hidden slab touch unknown space: two voxels' worth is given up
    lost = near_unknown & ~mem.free.reshape(-1)
    assert lost.any() and (c[lost, 0] > 0.35 - 1e-9).all()
    assert mem.free.reshape(-1)[pocket].all()


def test_interval_test_with_open_intervals_is_the_old_test():
    """ends = +inf and agains = U give the membership of U alone (the rules off)."""
    rng = np.random.default_rng(3)
    cfg = EnvConfig()
    kin = ArmKinematics(cfg.arm)
    cam = pinhole_from_config(cfg.perception.cameras[0])
    grid = CSpaceGrid(kin.lower_limit_rad, kin.upper_limit_rad, np.full(3, 0.35))
    table = build_table(kin, cam, grid, 0.06, progress=False)
    u = np.where(rng.random(cam.n_pixels) < 0.1, rng.uniform(1.5, 2.5, cam.n_pixels), np.inf)
    old, new = CObstacleMap([table], 0.05), CObstacleMap([table], 0.05)
    old.set_frames([u])
    new.set_frames([u], [np.where(np.isfinite(u), 1e9, np.inf)], [u])  # a finite end far away: the interval path
    np.testing.assert_array_equal(old.full_map(), new.full_map())
    cells = np.arange(grid.n_cells)
    np.testing.assert_array_equal(old.query_cells(cells).in_obstacle, new.query_cells(cells).in_obstacle)
    # a bounded body: only cells reaching into [U, U + 0.1] or beyond U + 0.5 stay
    bounded = CObstacleMap([table], 0.05)
    bounded.set_frames([u], [u + 0.1], [u + 0.5])
    assert not (bounded.full_map() & ~old.full_map()).any()
    np.testing.assert_array_equal(bounded.full_map(), bounded.query_cells(cells).in_obstacle)


def test_frames_of_cameras_at_other_rates_enter_at_their_own_times():
    """A frame older than the memory counts only eroded to the memory's time, and a second
    frame at the same time adds no staleness: what was free at 0 s is not free at 0.2 s
    unless seen again (cameras at different rates, review finding)."""
    mem = _memory()
    everything = np.ones(mem.shape, dtype=bool)
    centre_voxel = tuple(s // 2 for s in mem.shape)
    mem.add(0.0, everything)
    only_edge = np.zeros(mem.shape, dtype=bool)
    mem.add(0.2, only_edge)  # a newer frame that sees nothing free: 0.2 s at 2 m/s = 8 voxels eroded
    assert mem.time_s == 0.2
    assert mem.free[centre_voxel]  # deep inside the region free at 0 s
    assert not mem.free[0, 0, 0]  # near the grid's border, where people can come from
    before = mem.free.copy()
    mem.add(0.1, everything)  # an older frame of another camera, eroded by 4 voxels to 0.2 s
    assert mem.time_s == 0.2
    assert (mem.free >= before).all() and mem.free.sum() > before.sum()
    assert not mem.free[0, 0, 0] and mem.free[4, 4, 4] and not mem.free[3, 3, 3]
    mem.use_until(0.3)
    assert mem.usable.sum() < mem.free.sum()
    with pytest.raises(ValueError, match="before the memory's time"):
        mem.use_until(0.1)
