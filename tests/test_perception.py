"""Depth camera, M_DM tables and their cache, and the C-obstacle against ground truth."""

import contextlib
import warnings

import numpy as np
import pybullet as pb
import pytest

from softarm_env.config import EnvConfig, replace
from softarm_env.perception import CObstacleMap, CSpaceGrid, load_or_build_table
from softarm_env.perception.depth_table import CacheWarning, build_table, inflation_m
from softarm_env.perception.distance import cartesian_distance_m, segment_distance
from softarm_env.robot import ArmBody, ArmKinematics
from softarm_env.sensors.camera import DepthCamera, pinhole_from_config
from softarm_env.sim import PhysicsClient
from softarm_env.world.ground_truth import geometric_distance
from softarm_env.world.motions import PersonConfig, ScenarioConfig
from softarm_env.world.people import People

CFG = EnvConfig()
KIN = ArmKinematics(CFG.arm)
MARGIN = CFG.perception.margin_m
CAMERAS = (CFG.perception.cameras[0], replace(CFG.perception.cameras[0], position_m=(1.2, 1.5, 1.3)))


@pytest.fixture(scope="module")
def grid():
    return CSpaceGrid(KIN.lower_limit_rad, KIN.upper_limit_rad, np.radians([10.0, 10.0, 10.0]))


@pytest.fixture(scope="module")
def worlds():
    """A world with the arm (ground truth) and one with the people alone (the cameras'
    view of them, unoccluded by the arm)."""
    arm_world = PhysicsClient(0.001, 9.81, 50)
    view_world = PhysicsClient(0.001, 9.81, 50)
    yield arm_world, ArmBody(arm_world, CFG.arm, CFG.sim.lateral_friction), view_world
    arm_world.close()
    view_world.close()


def _tables(grid, cams):
    return [build_table(KIN, cam.model, grid, inflation_m(KIN, cam.model, grid, MARGIN), progress=False) for cam in cams]


def test_depth_of_a_known_plane_matches_within_noise():
    sim = PhysicsClient(0.001, 9.81, 50)
    try:
        cfg = replace(
            CAMERAS[0], position_m=(0.0, 0.0, 2.0), look_at_m=(0.0, 0.0, 0.0), up=(0.0, 1.0, 0.0), dropout_probability=0.0
        )
        cam = DepthCamera(sim, cfg)
        cam.reset(np.random.default_rng(0))
        depth, _ = cam.render()  # the floor plane z = 0 seen from 2 m straight above
        np.testing.assert_allclose(depth, 2.0, atol=2e-3)
        noisy = cam.add_noise(depth)
        sigma = cfg.noise_std_base_m + cfg.noise_std_per_m2 * 4.0
        err = noisy - 2.0
        assert abs(err.mean()) < 4 * sigma / np.sqrt(err.size)
        assert err.std() == pytest.approx(sigma, rel=0.1)
        # same seed, same noisy frame; other seed, other frame
        cam.reset(np.random.default_rng(7))
        a = cam.add_noise(depth)
        cam.reset(np.random.default_rng(7))
        np.testing.assert_array_equal(a, cam.add_noise(depth))
        cam.reset(np.random.default_rng(8))
        assert not np.array_equal(a, cam.add_noise(depth))
        # the range limit gives +inf (no return), dropout NaN (an invalid pixel)
        far = DepthCamera(sim, replace(cfg, max_range_m=1.5, dropout_probability=0.0))
        assert np.all(np.isinf(far.render()[0]))
        drop = DepthCamera(sim, replace(cfg, dropout_probability=0.2))
        drop.reset(np.random.default_rng(1))
        assert np.isnan(drop.add_noise(depth)).mean() == pytest.approx(0.2, abs=0.03)
    finally:
        sim.close()


def test_latency_delays_frames_by_whole_frames():
    sim = PhysicsClient(0.001, 9.81, 50)
    try:
        cam = DepthCamera(
            sim, replace(CAMERAS[0], latency_frames=2, noise_std_base_m=0.0, noise_std_per_m2=0.0, dropout_probability=0.0)
        )
        cam.reset(np.random.default_rng(0))
        shape = sim.client.createCollisionShape(pb.GEOM_SPHERE, radius=0.1)
        visual = sim.client.createVisualShape(pb.GEOM_SPHERE, radius=0.1)
        body = sim.client.createMultiBody(0.0, shape, visual)
        delivered, truth = [], []
        for k in range(5):
            sim.client.resetBasePositionAndOrientation(body, [0.3, -0.2 + 0.1 * k, 0.4], [0, 0, 0, 1])
            truth.append(cam.render()[1] == body)  # where the sphere is, right now
            delivered.append(cam.capture([body], -1, np.zeros(3)).obstacle_m)
        np.testing.assert_array_equal(delivered[1], delivered[0])  # buffer filling: oldest frame
        np.testing.assert_array_equal(delivered[2], delivered[0])
        for k in (3, 4):  # then frame k - 2
            np.testing.assert_array_equal(np.isfinite(delivered[k]), truth[k - 2])
        assert not np.array_equal(truth[4], truth[2])
    finally:
        sim.close()


def test_table_matches_a_pybullet_render_of_the_arm(worlds, grid):
    sim, arm, _ = worlds
    cam = DepthCamera(sim, CAMERAS[0])
    table = build_table(KIN, cam.model, grid, 0.0, progress=False)
    for cell in (100, 1500, 2500):
        arm.reset(grid.cells()[cell])
        depth, seg = cam.render()
        front, _ = table.depth_maps(cell)
        mine = np.isfinite(front)
        # pybullet also draws the column and the yaw housing, which the table leaves out
        arm_pixels = seg == arm.body_id
        assert mine.sum() >= 10 and (mine & ~arm_pixels).sum() <= 0.1 * mine.sum()
        both = mine & arm_pixels & np.isfinite(depth)
        gap = np.zeros_like(depth)
        np.subtract(depth, front, out=gap, where=both)
        both &= np.abs(gap) < 0.2
        assert np.median(np.abs(depth[both] - front[both])) < 0.01


@contextlib.contextmanager
def placed_in_both(worlds, scenario, rng):
    """The same people in the ground-truth world and in the cameras' world; removed after."""
    sim, _, view = worlds
    truth = People(sim, scenario, CFG.people.body_parts, CFG.people.layout, CFG.sim.lateral_friction)
    seen = People(view, scenario, CFG.people.body_parts, CFG.people.layout, CFG.sim.lateral_friction)
    truth.reset(rng)
    seen.reset(rng)
    try:
        yield truth, seen
    finally:
        for world, people in ((sim, truth), (view, seen)):
            for b in people.body_ids:
                world.client.removeBody(b)


def _random_people(rng, n):
    for _ in range(n):
        wrist = rng.uniform([0.1, -0.5, 0.15], [0.6, 0.5, 0.8])
        shoulder = wrist + np.array([0.0, -0.5 if wrist[1] < 0 else 0.5, 0.2])
        yield ScenarioConfig(
            people=(PersonConfig(parts=("hand", "forearm", "upper_arm"), shoulder_m=tuple(shoulder), wrist_m=tuple(wrist)),)
        )


def _frames_and_truth(cams, arm, cells, truth_people, seen_people):
    """O_DM per camera (the people alone) and the geometric C-obstacle of the cells."""
    frames = []
    for cam in cams:
        depth, seg = cam.render()
        frames.append(np.where(np.isin(seg, seen_people.body_ids), depth, np.inf))
    return frames, geometric_distance(arm, truth_people.body_ids, cells, 0.2) <= MARGIN


@pytest.mark.slow
def test_depth_cobstacle_contains_the_geometric_one(worlds, grid):
    """Recall >= 0.99 of the geometric C-obstacle (distance <= margin) over many poses,
    cells on its boundary (a grid neighbour outside it) excused; precision reported; two
    cameras not less precise than one."""
    sim, arm, view = worlds
    cams = [DepthCamera(view, c) for c in CAMERAS]
    tables = _tables(grid, cams)
    cells = grid.cells()
    hits = {1: 0, 2: 0}
    claimed = {1: 0, 2: 0}
    true_interior, found_interior, true_total, found_total = 0, {1: 0, 2: 0}, 0, {1: 0, 2: 0}
    rng = np.random.default_rng(0)
    for scenario in _random_people(rng, 10):
        with placed_in_both(worlds, scenario, rng) as (truth_people, seen_people):
            frames, geo = _frames_and_truth(cams, arm, cells, truth_people, seen_people)
        g = np.pad(geo.reshape(grid.shape), 1, constant_values=True)  # outside the grid counts as in
        interior = g[1:-1, 1:-1, 1:-1].copy()
        for axis in range(3):
            for shift in (1, -1):
                interior &= np.roll(g, shift, axis=axis)[1:-1, 1:-1, 1:-1]
        interior = interior.ravel()
        true_interior += interior.sum()
        true_total += geo.sum()
        for n in (1, 2):
            cmap = CObstacleMap(tables[:n], MARGIN)
            cmap.set_frames(frames[:n])
            dep = cmap.full_map()
            hits[n] += (dep & geo).sum()
            claimed[n] += dep.sum()
            found_interior[n] += (dep & interior).sum()
            found_total[n] += (dep & geo).sum()
    assert true_interior > 100 and true_total > 500
    precision = {n: hits[n] / claimed[n] for n in (1, 2)}
    print(
        f"recall (interior) 1 cam {found_interior[1] / true_interior:.4f}, 2 cams "
        f"{found_interior[2] / true_interior:.4f}; recall (all) {found_total[1] / true_total:.4f}, "
        f"{found_total[2] / true_total:.4f}; precision 1 cam {precision[1]:.3f}, 2 cams {precision[2]:.3f}"
    )
    for n in (1, 2):
        assert found_interior[n] / true_interior >= 0.99
    assert precision[2] >= precision[1]


@pytest.mark.slow
def test_neighbourhood_query_agrees_with_full_map(worlds, grid):
    sim, arm, view = worlds
    cam = DepthCamera(view, CAMERAS[0])
    tables = _tables(grid, [cam])
    scenario = next(_random_people(np.random.default_rng(3), 1))
    people = People(view, scenario, CFG.people.body_parts, CFG.people.layout, CFG.sim.lateral_friction)
    people.reset(np.random.default_rng(0))
    depth, seg = cam.render()
    cmap = CObstacleMap(tables, MARGIN)
    cmap.set_frames([np.where(np.isin(seg, people.body_ids), depth, np.inf)])
    full, dmin = cmap.full_map(), cmap.d_min_full()
    assert full.any() and (~full).any()
    q = np.array([0.2, 0.6, 0.3])
    near = cmap.neighbourhood(q, 0.5)
    assert len(near.cells) > 10
    np.testing.assert_array_equal(near.in_obstacle, full[near.cells])
    np.testing.assert_allclose(near.d_min_m, dmin[near.cells])
    fast = cmap.neighbourhood(q, 0.5, snap=True, with_d_min=False)
    np.testing.assert_array_equal(fast.in_obstacle, full[fast.cells])
    assert cmap.d_min_at(q) == pytest.approx(dmin[grid.nearest_cell(q)])
    # the snapped answer is kept for the same cell, radius and d_min flag until new frames come
    same_cell = grid.centres(np.array([grid.nearest_cell(q)]))[0] + 0.2 * grid.step_rad
    assert cmap.neighbourhood(same_cell, 0.5, snap=True, with_d_min=False) is fast
    assert not fast.in_obstacle.flags.writeable
    assert len(cmap.neighbourhood(q, 0.3, snap=True, with_d_min=False).cells) < len(fast.cells)
    assert not np.isnan(cmap.neighbourhood(q, 0.5, snap=True).d_min_m).any()  # with d_min: another answer
    cmap.set_frames([np.zeros(depth.shape)])  # every ray possibly occupied from the camera on
    assert cmap.neighbourhood(q, 0.5, snap=True, with_d_min=False).in_obstacle.all()
    assert cmap.d_min_at(q) < 0.0
    cmap.set_frames([np.full(depth.shape, np.inf)])  # nobody seen: nothing in the C-obstacle
    assert not cmap.neighbourhood(q, 0.5, snap=True, with_d_min=False).in_obstacle.any()
    assert cmap.d_min_at(q) == np.inf
    cmap.set_frames([np.where(np.isin(seg, people.body_ids), depth, np.inf)])
    # two cameras: the same agreement through the combination rules
    cams = [DepthCamera(view, c) for c in CAMERAS]
    two = CObstacleMap(_tables(grid, cams), MARGIN)
    frames = []
    for c in cams:
        depth, seg = c.render()
        frames.append(np.where(np.isin(seg, people.body_ids), depth, np.inf))
    two.set_frames(frames)
    full2, dmin2 = two.full_map(), two.d_min_full()
    near2 = two.neighbourhood(q, 0.5)
    np.testing.assert_array_equal(near2.in_obstacle, full2[near2.cells])
    np.testing.assert_allclose(near2.d_min_m, dmin2[near2.cells])
    np.testing.assert_array_equal(two.neighbourhood(q, 0.5, with_d_min=False).in_obstacle, full2[near2.cells])
    assert two.d_min_at(q) == pytest.approx(dmin2[grid.nearest_cell(q)])
    assert np.all(np.linalg.norm(grid.centres(near.cells) - q, axis=1) <= 0.5)
    # an arm whose near side lies behind the obstacle surface is in the grey area
    assert (dmin <= 0).any() and np.all(full[dmin <= 0])
    for b in people.body_ids:
        view.client.removeBody(b)


def test_cartesian_distance_bounds_true_distance(worlds):
    """The back-projected estimate never exceeds the true distance by more than a pixel."""
    sim, arm, view = worlds
    cam = DepthCamera(view, CAMERAS[0])
    footprint = cam.model.pixel_footprint_m(2.5)
    rng = np.random.default_rng(5)
    for scenario in _random_people(rng, 5):
        q = np.array([0.0, 0.5, -0.5])
        with placed_in_both(worlds, scenario, rng) as (truth_people, seen_people):
            depth, seg = cam.render()
            frame = np.where(np.isin(seg, seen_people.body_ids), depth, np.inf)
            true = geometric_distance(arm, truth_people.body_ids, q[None], 2.0)[0]
        caps = KIN.capsules(q)
        est = cartesian_distance_m(cam.model, frame, caps.p0[0, 2:], caps.p1[0, 2:], caps.radius_m[2:])
        assert est <= true + footprint


def test_segment_distance():
    a0, a1 = np.array([0.0, 0, 0]), np.array([1.0, 0, 0])
    assert segment_distance(a0, a1, np.array([0.5, 1, 0]), np.array([0.5, 2, 0])) == pytest.approx(1.0)
    assert segment_distance(a0, a1, np.array([2.0, 0, 0]), np.array([3.0, 0, 0])) == pytest.approx(1.0)
    assert segment_distance(a0, a1, np.array([0.5, -1, 1]), np.array([0.5, 1, 1])) == pytest.approx(1.0)


def test_cache_rebuilds_corrupt_and_reuses_good(tmp_path, grid):
    model = pinhole_from_config(CAMERAS[0])
    small = CSpaceGrid(KIN.lower_limit_rad, KIN.upper_limit_rad, np.radians([30.0, 30.0, 30.0]))
    with pytest.warns(CacheWarning, match="no cached depth table"):
        table, path = load_or_build_table(KIN, model, small, 0.05, tmp_path, progress=False)
    assert path.exists() and table.n_entries > 0
    mtime = path.stat().st_mtime_ns
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        again, _ = load_or_build_table(KIN, model, small, 0.05, tmp_path, progress=False)
    assert path.stat().st_mtime_ns == mtime  # reused, not rebuilt
    np.testing.assert_array_equal(again.back_mm, table.back_mm)
    # flip bytes in the middle of the file: detected, rebuilt, same content
    data = bytearray(path.read_bytes())
    mid = len(data) // 2
    data[mid : mid + 64] = bytes(64)
    path.write_bytes(bytes(data))
    with pytest.warns(CacheWarning, match="rebuilding"):
        rebuilt, _ = load_or_build_table(KIN, model, small, 0.05, tmp_path, progress=False)
    np.testing.assert_array_equal(rebuilt.back_mm, table.back_mm)
    # a readable file that was written for other geometry (a mismatched key)
    from softarm_env.perception.depth_table import save_table, table_key

    save_table(rebuilt, path, table_key(KIN, model, small, 0.07))
    with pytest.warns(CacheWarning, match="key mismatch"):
        load_or_build_table(KIN, model, small, 0.05, tmp_path, progress=False)
    # truncated file
    path.write_bytes(path.read_bytes()[:100])
    with pytest.warns(CacheWarning):
        load_or_build_table(KIN, model, small, 0.05, tmp_path, progress=False)
    # other geometry: other key, other file
    with pytest.warns(CacheWarning, match="no cached depth table"):
        _, other = load_or_build_table(KIN, model, small, 0.06, tmp_path, progress=False)
    assert other != path
    assert not list(tmp_path.glob("*.tmp"))


def true_arm_person_distance_m(base) -> float:
    """pybullet's closest distance (m) from the arm's two links to any person's part."""
    return min(
        base.sim.closest_distance_m(base.robot.body.body_id, link, body, 3.0)
        for link in (1, 2)
        for body in base.people.body_ids
    )


@pytest.mark.parametrize("rules", [False, True])
def test_env_reports_distances_below_the_true_one_as_a_hand_approaches(make_env, rules):
    """The Cartesian estimate never exceeds the true arm-to-person distance; with the
    paper's unbounded grey area (memory and body model off) it shrinks as the hand comes."""
    config = {"people": {"scenario": "hand_approach_slow"}, "perception": {"memory": rules, "body_model": rules}}
    env = make_env(config=config)
    obs, info = env.reset(seed=0)
    base = env.unwrapped
    sl = base.obs_slices
    first = info["cartesian_distance_m"]
    hold = np.zeros(6, dtype=np.float32)
    for step in range(150):  # the arm holds still-ish while the hand comes closer
        obs, *_, info = env.step(hold)
        if step % 25 == 0:
            true = true_arm_person_distance_m(base)
            assert info["cartesian_distance_m"] <= true + 0.02  # frames are one period old
    if not rules:
        assert info["cartesian_distance_m"] < first
    assert obs[sl["cartesian_distance_m"]][0] == pytest.approx(info["cartesian_distance_m"], abs=1e-4)
    assert np.isfinite(obs).all()


def test_grid_neighbourhood_matches_brute_force(grid):
    cells = grid.cells()
    rng = np.random.default_rng(0)
    for _ in range(50):
        q = rng.uniform(grid.lower_rad - 0.1, grid.upper_rad + 0.1)
        r = rng.uniform(0.05, 0.6)
        brute = np.flatnonzero(np.sum((cells - q) ** 2, axis=1) <= r * r)
        np.testing.assert_array_equal(grid.neighbourhood(q, r), brute)


def test_cell_neighbourhood_is_that_of_the_cell_centre(grid):
    q = np.array([0.11, 0.52, -0.3])
    cell = grid.nearest_cell(q)
    centre = grid.centres(np.array([cell]))[0]
    np.testing.assert_array_equal(grid.cell_neighbourhood(cell, 0.4), grid.neighbourhood(centre, 0.4))
    assert grid.cell_neighbourhood(cell, 0.4) is grid.cell_neighbourhood(cell, 0.4)  # memoised


def test_people_quaternions_and_motions():
    import pybullet as pb_

    from softarm_env.world.motions import MotionConfig, MotionScript
    from softarm_env.world.people import quat_z_to

    dirs = np.array([[0, 0, 1], [1, 0, 0], [0, 1, 0], [1, 2, -3], [0, 0, -1]], float)
    for d, q in zip(dirs, quat_z_to(dirs)):
        z_axis = np.array(pb_.getMatrixFromQuaternion(q.tolist())).reshape(3, 3)[:, 2]
        np.testing.assert_allclose(z_axis, d / np.linalg.norm(d), atol=1e-9)
    script = MotionScript(
        MotionConfig(kind="approach", end_m=(1.0, 0.0, 0.0), speed_m_per_s=0.5, start_delay_s=1.0),
        np.zeros(3),
        np.random.default_rng(0),
    )
    pts = script.positions(np.array([0.0, 1.0, 2.0, 3.0, 10.0]))
    np.testing.assert_allclose(pts[:, 0], [0.0, 0.0, 0.5, 1.0, 1.0])
    through = MotionScript(
        MotionConfig(kind="pass_through", end_m=(1.0, 0.0, 0.0), speed_m_per_s=1.0), np.zeros(3), np.random.default_rng(0)
    )
    assert through.position(3.0)[0] == pytest.approx(3.0)


def test_hiding_the_floor_leaves_o_dm_unchanged(worlds):
    sim, arm, view = worlds
    scenario = next(_random_people(np.random.default_rng(11), 1))
    with placed_in_both(worlds, scenario, np.random.default_rng(0)) as (truth_people, _):
        cam = DepthCamera(sim, CAMERAS[0])
        cam.reset(np.random.default_rng(3))
        with_floor = cam.capture(truth_people.body_ids, arm.body_id, np.zeros(3)).obstacle_m
        cam.reset(np.random.default_rng(3))
        with sim.floor_hidden():
            frame = cam.capture(truth_people.body_ids, arm.body_id, np.zeros(3))
            depth, without_floor = frame.depth_m, frame.obstacle_m
        np.testing.assert_array_equal(with_floor, without_floor)
        assert np.isfinite(with_floor).any()
        assert not np.isfinite(depth[-1]).any()  # the bottom row saw the floor before
        assert np.isfinite(cam.render()[0][-1]).all()  # and sees it again after


def test_seen_person_distance_tracks_the_hand_and_ignores_unseen_space(make_env):
    """The distance to the seen people's surfaces follows the true distance of an approaching
    hand (frames one period old, depth noise), is not below the estimate that also counts
    unseen space in this scene (a hand within the arm's reach), and is the observation's last
    slot when asked for."""
    config = {"people": {"scenario": "hand_approach_slow"}, "observation": {"seen_person_distance": True}}
    env = make_env(config=config)
    obs, info = env.reset(seed=0)
    base = env.unwrapped
    sl = base.obs_slices
    assert sl["seen_person_distance_m"].stop == obs.shape[0]
    hold = np.zeros(6, dtype=np.float32)
    seen = []
    for step in range(150):
        obs, *_, info = env.step(hold)
        if step % 25 == 24:
            true = true_arm_person_distance_m(base)
            assert info["seen_person_distance_m"] >= info["cartesian_distance_m"] - 1e-9
            assert abs(info["seen_person_distance_m"] - true) < 0.05
            seen.append(info["seen_person_distance_m"])
    assert seen[-1] < seen[0]  # the hand came closer
    assert obs[sl["seen_person_distance_m"]][0] == pytest.approx(info["seen_person_distance_m"], abs=1e-4)


def test_the_cell_neighbourhood_memo_is_bounded_and_answers_as_before():
    from softarm_env.perception.grid import NEIGHBOURHOOD_MEMO_CELLS, CSpaceGrid

    grid = CSpaceGrid(np.array([-1.3, -0.35, -1.57]), np.array([1.3, 1.4, 1.57]), np.full(3, 0.0873))
    first = grid.cell_neighbourhood(0, 0.4).copy()
    for cell in range(NEIGHBOURHOOD_MEMO_CELLS + 50):
        grid.cell_neighbourhood(cell, 0.4)
    assert len(grid._cell_neighbourhoods) == NEIGHBOURHOOD_MEMO_CELLS  # a long run's memo stays this size
    np.testing.assert_array_equal(grid.cell_neighbourhood(0, 0.4), first)  # recomputed after eviction, the same
    np.testing.assert_array_equal(first, grid.neighbourhood(grid.centres(np.array([0]))[0], 0.4))
