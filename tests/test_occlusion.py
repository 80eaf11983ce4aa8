"""The C-obstacle never calls unseen space free: people the arm hides from a camera
(touching it, within the margin, under it, beside the elbow, a whole person behind it) are
in the C-obstacle of each camera alone and of the default pair, with the env's own camera
pipeline (noise and dropout on) and the arm rendered in place."""

import numpy as np
import pytest
from occlusion import POSES, camera_setups, make_env, measure

from softarm_env.config import EnvConfig
from softarm_env.perception.visibility import clear_until_m, possibly_occupied_from_m
from softarm_env.sensors.camera import pinhole_from_config

COARSE = {"grid_resolution_rad": [0.1745, 0.1745, 0.1745]}  # 10 degrees: the same rules, faster truth


@pytest.mark.slow
@pytest.mark.parametrize("setup", list(camera_setups()))
def test_recall_of_hidden_people_is_at_least_99_percent(setup):
    env = make_env(camera_setups()[setup], **COARSE)
    try:
        counts = measure(env, POSES, seeds=(0,))
    finally:
        env.close()
    print(f"{setup}: recall {counts.recall:.4f}, precision {counts.precision:.3f}")
    assert counts.true > 1000
    assert counts.recall >= 0.99


def test_the_present_configuration_is_not_in_its_own_c_obstacle():
    """With nobody in view, the arm's own shadow does not put the arm's cell or (with two
    cameras) any cell near it into the C-obstacle."""
    for cams, near_allowed in ((camera_setups()["both (fused)"], 0), (camera_setups()["cam 0 alone"], None)):
        env = make_env(cams, **COARSE)
        try:
            for seed in range(3):
                env.reset(seed=seed)
                base = env.unwrapped
                cm, q = base.perception.cobstacle, base.robot.q
                assert not cm.full_map()[cm.grid.nearest_cell(q)]
                if near_allowed is not None:
                    assert base.obstacle_cells_near().shape[0] == near_allowed
        finally:
            env.close()


def test_pixel_states():
    depth = np.array([[1.0, np.nan, 2.0], [np.inf, 1.5, np.nan]])
    person = np.array([[True, False, False], [False, False, False]])
    arm = np.array([[False, False, False], [False, True, False]])
    arm_back = np.full(depth.shape, -np.inf)
    arm_back[1, 1] = 1.6
    clear = clear_until_m(depth, person, arm, arm_back)
    assert clear[0, 0] == 1.0  # a person seen at 1 m
    assert clear[0, 1] == 1.0  # dropped: its smallest valid neighbour (the person)
    assert clear[0, 2] == np.inf and clear[1, 0] == np.inf  # background and no return: free
    assert clear[1, 1] == 1.6  # behind the arm: unknown from its far side on
    assert clear[1, 2] == 1.6  # dropped, next to the arm: from its far side on
    unknown = clear_until_m(depth, person, arm, arm_back, dropout_fill="unknown")
    assert unknown[0, 1] == 0.0 and unknown[1, 2] == 0.0
    with pytest.raises(ValueError, match="dropout_fill"):
        clear_until_m(depth, person, arm, arm_back, dropout_fill="guess")


def test_one_camera_shadow_starts_beyond_the_present_grown_arm():
    cam = pinhole_from_config(EnvConfig().perception.cameras[0])
    h, w = cam.height_px, cam.width_px
    clear = np.full((h, w), np.inf)
    clear[10, 10] = 2.0  # the arm's far side
    arm = np.zeros((h, w), bool)
    arm[10, 10] = True
    near, far = np.full((h, w), np.inf), np.full((h, w), -np.inf)
    near[10, 10], far[10, 10] = 1.9, 2.06  # the grown arm's near and far side
    person = np.full((h, w), np.inf)
    (u,), (start,) = possibly_occupied_from_m([cam], [clear], [person], [arm], [(near, far)], np.zeros(3), 5.0, 0.05, 0.05)
    assert u[10, 10] == pytest.approx(2.06 + 0.05 + 1e-3)  # the C-obstacle test subtracts the margin
    assert start[10, 10] == pytest.approx(2.06 + 1e-3)  # where unseen space starts
    assert np.isinf(u[0, 0])


@pytest.mark.slow
@pytest.mark.parametrize("speed", [1.0, 2.0])
def test_recall_with_hands_moving_behind_the_arm_at_up_to_v_max(speed):
    """Hands passing through the arm's shadow at up to v_max (2 m/s), memory and body model
    on, the default pair of cameras: recall >= 0.99 at the frame's capture time."""
    from occlusion import MOVING_POSES, measure_moving

    env = make_env(camera_setups()["both (fused)"], **COARSE)
    try:
        frame = [measure_moving(env, pose, speed).frame for pose in MOVING_POSES[:2]]
    finally:
        env.close()
    true, found = sum(c.true for c in frame), sum(c.found for c in frame)
    print(f"{speed} m/s: recall {found / true:.4f} over {true} cell-frames")
    assert true > 1000
    assert found / true >= 0.99
