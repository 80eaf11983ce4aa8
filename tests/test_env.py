import gymnasium as gym
import numpy as np
import pytest
from conftest import connected_clients, rollout
from gymnasium.utils.env_checker import check_env as gym_check_env
from stable_baselines3.common.env_checker import check_env as sb3_check_env


def test_gymnasium_and_sb3_checkers_pass(make_env):
    env = make_env()
    gym_check_env(env.unwrapped, skip_render_check=True)
    sb3_check_env(make_env(), warn=True)


def test_same_seed_same_trajectory_and_different_seeds_differ(make_env):
    a, b = make_env(), make_env()
    actions = np.random.default_rng(1).uniform(-1, 1, size=(60, 6)).astype(np.float32)
    # b does something else first: its history must not leak into the episode
    rollout(b, actions[::-1], seed=5)
    ra, rb = rollout(a, actions, seed=3), rollout(b, actions, seed=3)
    assert len(ra) == len(rb)
    for x, y in zip(ra, rb):
        np.testing.assert_array_equal(x, y)
    _, info3 = a.reset(seed=3)
    _, info4 = a.reset(seed=4)
    assert not np.allclose(info3["target_angle_rad"], info4["target_angle_rad"])
    assert not np.allclose(info3["start_angle_rad"], info4["start_angle_rad"])


def test_same_seed_same_episode_with_a_moving_person_and_camera_noise(make_env):
    cfg = {"people": {"scenario": "random_waypoints"}}
    a, b = make_env(config=cfg), make_env(config=cfg)
    actions = np.random.default_rng(4).uniform(-1, 1, size=(80, 6)).astype(np.float32)
    rollout(b, actions[::-1], seed=1)  # other history first
    ra, rb = rollout(a, actions, seed=9), rollout(b, actions, seed=9)
    for x, y in zip(ra, rb):
        np.testing.assert_array_equal(x, y)
    np.testing.assert_array_equal(a.unwrapped.perception.obstacle_frames[0], b.unwrapped.perception.obstacle_frames[0])
    assert np.isfinite(a.unwrapped.perception.obstacle_frames[0]).any()  # the person was seen
    other = rollout(b, actions, seed=10)
    assert not all(np.array_equal(x, y) for x, y in zip(ra, other))


@pytest.mark.slow
def test_160x120_cameras_work(make_env, tmp_path):
    cams = [{"width_px": 160, "height_px": 120}]
    env = make_env(
        config={
            "people": {"scenario": "static_hand"},
            "perception": {"cameras": cams, "grid_resolution_rad": [0.3, 0.3, 0.3], "cache_dir": str(tmp_path)},
        }
    )
    obs, info = env.reset(seed=0)
    for _ in range(5):
        obs, *_, info = env.step(np.zeros(6, dtype=np.float32))
    assert env.unwrapped.perception.obstacle_frames[0].shape == (120, 160)
    assert np.isfinite(info["cartesian_distance_m"]) and np.isfinite(obs).all()


def test_two_envs_do_not_disturb_each_other(make_env):
    actions = np.random.default_rng(2).uniform(-1, 1, size=(40, 6)).astype(np.float32)
    alone = rollout(make_env(), actions, seed=7)
    a, b = make_env(), make_env()
    a.reset(seed=7)
    b.reset(seed=8)
    out = [None]
    for act in actions:  # interleave steps of the two envs
        obs_a, r, *_ = a.step(act)
        b.step(-act)
        out.append(np.append(obs_a, r))
    for x, y in zip(alone[1:], out[1:]):
        np.testing.assert_array_equal(x, y)
    # the read-only depth tables are shared, not copied per env
    assert a.unwrapped.perception.tables[0] is b.unwrapped.perception.tables[0]
    assert not a.unwrapped.perception.tables[0].pixel.flags.writeable


@pytest.mark.slow
def test_close_twice_and_no_client_leak():
    before = connected_clients()
    env = gym.make("SoftArmHRC-v0")
    env.reset(seed=0)
    env.close()
    env.close()
    for i in range(100):
        env = gym.make("SoftArmHRC-v0")
        env.reset(seed=i)
        env.close()
    assert connected_clients() == before


@pytest.mark.slow
def test_thousand_random_steps_finite_and_reward_terms_sum(make_env):
    env = make_env()
    env.action_space.seed(0)
    obs, _ = env.reset(seed=0)
    for _ in range(1000):
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
        assert np.all(np.isfinite(obs)) and env.observation_space.contains(obs)
        terms = [v for k, v in info.items() if k.startswith("reward_")]
        assert len(terms) == 4 and reward == pytest.approx(sum(terms), abs=1e-12)
        if terminated or truncated:
            obs, _ = env.reset()


def test_impulse_is_zero_in_free_space(make_env):
    from agents import BaselinePolicy, arimoto_overrides

    env = make_env(overrides=arimoto_overrides())
    policy = BaselinePolicy(env)
    obs, _ = env.reset(seed=1)
    for _ in range(100):
        obs, _, terminated, truncated, info = env.step(policy.predict(obs)[0])
        assert info["impulse_ns"] == 0.0 and info["reward_impact"] == 0.0
        if terminated:
            break


def test_arm_hitting_the_floor_costs_impulse(make_env):
    """Drive the shoulder down at full torque and soft stiffness until the arm hits the
    floor: the impact impulse becomes positive and enters the reward."""
    env = make_env(config={"task": {"start_rad": [0.0, 0.0, -1.4], "target_rad": [0.0, 0.5, 0.0]}})
    env.reset(seed=0)
    base = env.unwrapped
    total = 0.0
    for _ in range(100):
        _, reward, *_, info = env.step(np.array([0, -1, -1, 1, 1, 1], dtype=np.float32))
        total += info["impulse_ns"]
    assert total > 0.0
    assert info["reward_impact"] == pytest.approx(-base.config.reward.impulse_weight_per_ns * info["impulse_ns"])


@pytest.mark.parametrize("bad", [np.full(6, np.nan), np.array([0, 0, np.inf, 0, 0, 0]), np.zeros(5), np.zeros((2, 6))])
def test_bad_actions_raise_value_error(make_env, bad):
    env = make_env()
    env.reset(seed=0)
    with pytest.raises(ValueError, match="action"):
        env.step(bad)


def test_out_of_range_actions_are_clipped(make_env):
    a, b = make_env(), make_env()
    a.reset(seed=0)
    b.reset(seed=0)
    big = np.array([5, -7, 2, 3, -4, 9], dtype=np.float32)
    oa, *_ = a.step(big)
    ob, *_ = b.step(np.clip(big, -1, 1))
    np.testing.assert_array_equal(oa, ob)


def test_physics_blowup_truncates_with_reason(make_env):
    env = make_env()
    env.reset(seed=0)
    base = env.unwrapped
    base.robot.vsa.substep_torque = lambda k, q, qdot: [1e9, 1e9, 1e9]  # a broken actuator model
    obs, reward, terminated, truncated, info = env.step(np.zeros(6, dtype=np.float32))
    assert truncated and not terminated
    assert info["truncation_reason"] == "physics_blowup"
    assert np.all(np.isfinite(obs)) and np.isfinite(reward)


def test_time_limit_truncates(make_env):
    env = make_env(config={"task": {"time_limit_s": 0.05}})
    env.reset(seed=0)
    for _ in range(5):
        *_, terminated, truncated, info = env.step(np.zeros(6, dtype=np.float32))
    assert truncated and info["truncation_reason"] == "time_limit"


@pytest.mark.slow
def test_raising_the_time_limit_alone_gives_the_longer_episode():
    """The env owns its time limit: no TimeLimit wrapper from the registry cuts it short."""
    env = gym.make("SoftArmHRC-v0", config={"task": {"time_limit_s": 8.0, "terminate_on_success": False}})
    env.reset(seed=0)
    steps, truncated, info = 0, False, {}
    while not truncated:
        *_, terminated, truncated, info = env.step(np.zeros(6, dtype=np.float32))
        steps += 1
        assert not terminated and steps <= 800
    env.close()
    assert steps == 800 and info["truncation_reason"] == "time_limit"
    # a faster control rate alone gives more steps in the same time
    fast = gym.make("SoftArmHRC-v0", config={"sim": {"control_dt_s": 0.005}})
    assert fast.unwrapped.max_episode_steps == 1000
    fast.close()


def test_rgb_render_shows_the_arm(make_env):
    env = make_env(render_mode="rgb_array")
    env.reset(seed=0)
    img = env.render()
    rc = env.unwrapped.config.render
    assert img.shape == (rc.height_px, rc.width_px, 3) and img.dtype == np.uint8
    orange = (img[..., 0] > 180) & (img[..., 1] > 100) & (img[..., 1] < 190) & (img[..., 2] < 80)
    assert orange.sum() > 50  # the orange links are in view


def test_human_render_without_display_is_a_clear_error(monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    from softarm_env.sim import DisplayUnavailableError

    with pytest.raises(DisplayUnavailableError, match="display"):
        gym.make("SoftArmHRC-v0", render_mode="human")


def test_unknown_render_mode_rejected():
    with pytest.raises(ValueError, match="render_mode"):
        gym.make("SoftArmHRC-v0", render_mode="ascii")
