"""Baseline controllers in the arm env: action modes, policies, and the paper's scenarios."""

import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env as gym_check_env
from stable_baselines3.common.env_checker import check_env as sb3_check_env
from stable_baselines3.common.evaluation import evaluate_policy

from agents import BaselinePolicy, baseline_overrides
from softarm_env.config import merge

HOLD = [0.0, 0.3, 0.0]


def scenario_config(scenario, start, target, seconds, mode="residual", hold=False, cforce=None, stiffness=None):
    # the paper's controlled impacts: the hand presses on (no withdrawal reflex)
    cfg = {
        "people": {"scenario": scenario, "withdrawal": {"enabled": False}},
        "task": {
            "start_rad": list(start),
            "target_rad": list(target),
            "time_limit_s": seconds,
            "terminate_on_success": not hold,
        },
        "controller": {"action_mode": mode},
    }
    return merge(cfg, baseline_overrides(cforce, stiffness))


def make_scenario_env(make_env, scenario, start, target, seconds, mode="residual", hold=False, cforce=None, stiffness=None):
    return make_env(config=scenario_config(scenario, start, target, seconds, mode, hold, cforce, stiffness))


def run(env, policy, seed=0):
    obs, info = env.reset(seed=seed)
    person_force = []
    while True:
        obs, reward, terminated, truncated, info = env.step(policy.predict(obs)[0])
        person_force.append(sum(info["peak_force_by_part_n"].values()))
        if terminated or truncated:
            return info, np.array(person_force)


@pytest.mark.parametrize("mode", ["absolute", "residual"])
def test_checkers_pass_in_both_modes(make_env, mode):
    env = make_env(config={"controller": {"action_mode": mode}, "people": {"scenario": "static_hand"}})
    gym_check_env(env.unwrapped, skip_render_check=True)
    sb3_check_env(env.unwrapped, warn=True)


@pytest.mark.slow
def test_dict_observation_with_depth_image(make_env):
    env = make_env(config={"observation": {"include_depth_image": True}, "people": {"scenario": "static_hand"}})
    gym_check_env(env.unwrapped, skip_render_check=True)
    obs, _ = env.reset(seed=0)
    cam = env.unwrapped.config.perception.cameras[0]
    assert obs["depth"].shape == (1, cam.height_px, cam.width_px)
    assert np.isfinite(obs["depth"]).all() and obs["depth"].min() < 3.0  # it sees the scene
    from stable_baselines3 import PPO

    model = PPO("MultiInputPolicy", env, n_steps=16, batch_size=16, device="cpu")
    action, _ = model.predict(obs)
    assert env.action_space.contains(action)


def test_zero_residual_is_the_baseline_step_for_step(make_env):
    """Residual mode with the zero action equals absolute mode fed the baseline's own
    (float64) command, step for step."""
    residual = make_env(config=scenario_config("hand_approach_fast", HOLD, HOLD, 1.5, hold=True))
    absolute = make_env(config=scenario_config("hand_approach_fast", HOLD, HOLD, 1.5, "absolute", hold=True))
    obs_r, _ = residual.reset(seed=3)
    obs_a, _ = absolute.reset(seed=3)
    saw_cforce = False
    for _ in range(150):
        obs_r, r_r, *_, info_r = residual.step(np.zeros(6, dtype=np.float32))
        obs_a, r_a, *_, info_a = absolute.step(absolute.unwrapped.base_action)
        np.testing.assert_array_equal(obs_r, obs_a)
        np.testing.assert_array_equal(info_r["final_action"], info_r["base_action"])
        assert r_r == r_a
        saw_cforce |= bool(np.any(info_r["cforce_nm"] != 0))
    assert saw_cforce  # the comparison covered steps where the C-force acted


def test_absolute_mode_baseline_policy_replays_the_observed_command(make_env):
    env = make_env(config=scenario_config("static_hand", [-0.8, 0.5, 0.3], [0.8, 0.5, 0.3], 1.0, "absolute"))
    obs, _ = env.reset(seed=0)
    action, _ = BaselinePolicy(env).predict(obs)
    np.testing.assert_array_equal(action, obs[env.unwrapped.obs_slices["base_action"]])
    *_, info = env.step(action)
    np.testing.assert_allclose(info["final_action"], info["base_action"], atol=1e-6)  # float32 rounding


def test_residual_action_moves_the_command_by_beta(make_env):
    env = make_env()
    env.reset(seed=0)
    a = np.array([0.5, -0.5, 0.0, 0.0, 0.0, -1.0], dtype=np.float32)
    *_, info = env.step(a)
    beta = env.unwrapped.config.controller.residual_scale
    np.testing.assert_allclose(info["final_action"], np.clip(info["base_action"] + beta * a, -1, 1), atol=1e-7)


def test_baseline_policy_works_with_sb3_evaluate_policy(make_env):
    """SB3's evaluate_policy drives the baseline through a seeded VecEnv and reports the
    return that the same episode gives in the package's runner; with nobody in the way the arm
    reaches the target (the success bonus). No person: an episode that has to creep round a
    hand ends at a time that depends on the machine's last bits (it failed CI on another CPU)."""
    from stable_baselines3.common.monitor import Monitor
    from stable_baselines3.common.vec_env import DummyVecEnv

    config = scenario_config("empty", [-0.8, 0.5, 0.3], [0.8, 0.5, 0.3], 8.0, cforce="pd", stiffness="cf_vsta")
    vec = DummyVecEnv([lambda: Monitor(make_env(config=config))])
    vec.seed(5)
    mean, std = evaluate_policy(BaselinePolicy(vec), vec, n_eval_episodes=1)
    from agents.evaluation.episodes import run_episode

    row = run_episode(BaselinePolicy(vec), make_env(config=config), seed=5)  # the package's runner
    assert row["success"] and mean > 20.0  # the success bonus (30) minus the time spent
    assert mean == pytest.approx(row["episode_return"], abs=1e-4)  # Monitor rounds the return to 6 digits


def _make_scenario_env_fn(seconds=3.0):
    import gymnasium as gym
    from stable_baselines3.common.monitor import Monitor

    cfg = {"people": {"scenario": "reach_and_retreat"}, "task": {"time_limit_s": seconds}}
    return lambda: Monitor(gym.make("softarm_env:SoftArmHRC-v0", config=cfg))  # imports the package in the worker


@pytest.mark.slow
def test_baseline_policy_over_a_subproc_vec_env_matches_single_envs():
    """evaluate_policy of the baseline over a SubprocVecEnv of 2 envs (seeds 0 and 1) gives
    the mean of the same two episodes run one env at a time."""
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

    _make_scenario_env_fn()().close()  # the depth tables are in the cache before the workers start
    vec = SubprocVecEnv([_make_scenario_env_fn(), _make_scenario_env_fn()])
    vec.seed(0)
    policy = BaselinePolicy(vec)
    mean_vec, _ = evaluate_policy(policy, vec, n_eval_episodes=2)
    vec.close()
    singles = []
    for seed in (0, 1):
        one = DummyVecEnv([_make_scenario_env_fn()])
        one.seed(seed)
        singles.append(evaluate_policy(policy, one, n_eval_episodes=1)[0])
        one.close()
    assert mean_vec == pytest.approx(np.mean(singles), abs=1e-9)
    assert singles[0] != singles[1]  # the two seeds are different episodes


@pytest.mark.slow
@pytest.mark.parametrize("cforce", ["static", "md", "pd", "cog"])
def test_baseline_reaches_target_around_a_static_hand(make_env, cforce):
    env = make_scenario_env(
        make_env, "static_hand", [-0.8, 0.5, 0.3], [0.8, 0.5, 0.3], 8.0, cforce=cforce, stiffness="cf_vsta"
    )
    info, person_force = run(env, BaselinePolicy(env))
    assert info["is_success"], info["distance_to_target_rad"]
    assert person_force.max() == 0.0  # no contact with the person


def test_without_cforce_the_arm_hits_the_static_hand(make_env):
    env = make_scenario_env(
        make_env, "static_hand", [-0.8, 0.5, 0.3], [0.8, 0.5, 0.3], 8.0, cforce="none", stiffness="cf_vsta"
    )
    _, person_force = run(env, BaselinePolicy(env))
    assert person_force.max() > 0.0


@pytest.mark.slow
def test_a_slow_hand_is_avoided(make_env):
    env = make_scenario_env(make_env, "hand_approach_slow", HOLD, HOLD, 5.0, hold=True, cforce="md", stiffness="cf_vsta")
    info, person_force = run(env, BaselinePolicy(env))
    assert person_force.max() == 0.0
    assert info["episode_impact"]["impulse_ns"] == 0.0


def _impact(make_env, scenario, start, target, seconds, stiffness):
    env = make_scenario_env(make_env, scenario, start, target, seconds, hold=True, cforce="md", stiffness=stiffness)
    info, _ = run(env, BaselinePolicy(env))
    return info["episode_impact"]


@pytest.mark.slow
def test_fast_hand_cf_vst_lowers_impulse_against_max(make_env):
    res = {s: _impact(make_env, "hand_approach_fast", HOLD, HOLD, 4.0, s) for s in ("max", "cf_vsta", "cf_vstb")}
    assert res["max"]["first_impact_time_s"] is not None
    # CF-VSTa (down to 68 %) cuts the clamping impulse by a third or more, CF-VSTb (down to 30 %) most of it
    assert res["cf_vsta"]["impulse_after_impact_ns"] < 0.7 * res["max"]["impulse_after_impact_ns"]
    assert res["cf_vstb"]["impulse_after_impact_ns"] < 0.2 * res["max"]["impulse_after_impact_ns"]
    for s in ("cf_vsta", "cf_vstb"):
        # the first hit is set by link inertia and the hand's contact stiffness, not joint
        # stiffness (massless muscles): peaks agree within a few percent
        assert res[s]["peak_force_n"] <= 1.02 * res["max"]["peak_force_n"]
    assert set(res["max"]["peak_force_by_part_n"]) <= {"hand", "forearm"}


@pytest.mark.slow
def test_clamp_cf_vst_lowers_impulse_and_v_vst_clamps_like_max(make_env):
    start, target = [0.0, 0.6, 0.0], [0.0, -0.2, 0.0]
    res = {s: _impact(make_env, "hand_clamp", start, target, 4.0, s) for s in ("max", "v_vst", "cf_vsta")}
    assert res["max"]["impulse_after_impact_ns"] > 1.0
    # CF-VSTa clamps less than MAX (the paper: 0.52x). Measured 0.53x before 2026-12-17's
    # changes, now 0.74x with the analytic camera and 0.63x with TinyRenderer: the softening
    # depends on the C-force the frames give while the arm lowers onto the hand
    assert res["cf_vsta"]["impulse_after_impact_ns"] < 0.8 * res["max"]["impulse_after_impact_ns"]
    assert res["v_vst"]["impulse_after_impact_ns"] > 0.8 * res["max"]["impulse_after_impact_ns"]


def test_cost_counts_steps_over_the_force_limit(make_env):
    cfg = scenario_config("hand_approach_fast", HOLD, HOLD, 1.5, hold=True, cforce="md", stiffness="max")
    lowered = [{"transient_force_limit_n": 10.0}] * 5  # each entry overrides default part i
    low = make_env(config={**cfg, "people": {**cfg["people"], "body_parts": lowered}})
    info, force = run(low, BaselinePolicy(low))
    assert info["episode_impact"]["cost"] == pytest.approx(np.sum(force > 10.0), abs=1.0)
    assert info["episode_impact"]["cost"] >= 1
    assert max(info["episode_impact"]["peak_limit_ratio_by_part"].values()) > 1.0


@pytest.mark.slow
def test_crash_cf_vst_lowers_peak_force_and_v_vst_presses_like_max(make_env):
    """The paper's VST crash test: the C-force only sets the stiffness (not the torque), so
    the arm sweeps into a hand held across its path."""
    sweep = ([-0.8, 0.5, 0.3], [0.8, 0.5, 0.3])
    res = {}
    for s in ("max", "v_vst", "cf_vsta", "cf_vstb"):
        cfg = merge(
            scenario_config("hand_block", *sweep, 4.0, hold=True, cforce="md", stiffness=s),
            {"controller": {"cforce_in_torque": False}},
        )
        env = make_env(config=cfg)
        info, _ = run(env, BaselinePolicy(env))
        res[s] = info["episode_impact"]
    assert res["max"]["peak_force_n"] > 20.0
    for s in ("cf_vsta", "cf_vstb"):
        assert res[s]["peak_force_n"] < res["max"]["peak_force_n"]
        assert res[s]["impulse_after_impact_ns"] <= res["max"]["impulse_after_impact_ns"]
    # V-VST: softer on the first hit (the arm was moving fast), but once stopped it is stiff
    # again and presses as hard as MAX (the paper: peak 0.81x, impulse 1.01x MAX's)
    assert res["v_vst"]["peak_force_n"] < res["max"]["peak_force_n"]
    assert res["v_vst"]["impulse_after_impact_ns"] >= 0.9 * res["max"]["impulse_after_impact_ns"]
    # the risk that does not cancel inside the C-obstacle keeps CF-VSTb soft while pressed in
    assert res["cf_vstb"]["impulse_after_impact_ns"] < 0.5 * res["max"]["impulse_after_impact_ns"]


def test_sb3_ppo_trains_on_the_residual_env(make_env):
    """A short PPO run on two envs in a DummyVecEnv (the set-up SB3 users take here)."""
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import DummyVecEnv

    envs = [make_env(config={"people": {"scenario": "static_hand"}}) for _ in range(2)]
    vec = DummyVecEnv([lambda e=e: e for e in envs])
    model = PPO("MlpPolicy", vec, n_steps=64, batch_size=64, n_epochs=1, seed=0, device="cpu")
    model.learn(total_timesteps=128)
    obs = vec.reset()
    actions, _ = model.predict(obs, deterministic=True)
    assert actions.shape == (2, 6) and np.all(np.abs(actions) <= 1.0)


def _latch_env(make_env, latch_s, mode="residual", controller=None, cforce="none", seconds=1.0):
    """The arm lowered onto a clamped hand (no withdrawal) with the contact latch at latch_s
    (without C-force it touches and latches within 1 s; with MD within 2.5 s)."""
    cfg = merge(
        scenario_config("hand_clamp", [0.0, 0.6, 0.0], [0.0, -0.2, 0.0], seconds, mode, True, cforce, "cf_vsta"),
        {"controller": {"contact_latch_s": latch_s, **(controller or {})}},
    )
    return make_env(config=cfg)


def _episode(env, action=None):
    """[(obs, info)] per step of an episode of the baseline (action None) or a constant action."""
    obs, _ = env.reset(seed=0)
    steps = []
    while True:
        obs, _, terminated, truncated, info = env.step(BaselinePolicy(env).predict(obs)[0] if action is None else action)
        steps.append((obs, info))
        if terminated or truncated:
            return steps


def test_contact_latch_hands_back_to_the_baseline_until_the_next_reset(make_env):
    env = _latch_env(make_env, 0.05)
    push = np.array([0, 0, 0, -0.5, -0.5, -0.5], dtype=np.float32)  # softer: it still lowers onto the hand
    steps = _episode(env, push)
    assert steps[-1][1]["contact_latched"]
    contact = np.array([i["peak_contact_force_n"] > 0 for _, i in steps])
    # the first step ending five unbroken steps of contact (0.05 s); the next one is the baseline's
    latched_from = 1 + next(k for k in range(4, len(contact)) if contact[k - 4 : k + 1].all())
    assert contact[:latched_from].sum() > 5  # a broken contact came first and did not latch
    for k, (_, info) in enumerate(steps):
        same = np.array_equal(info["final_action"], info["base_action"])
        assert same == (k >= latched_from), k  # the residual acts until the latch, then never
    env.reset(seed=0)  # a new episode: the residual acts again
    _, _, _, _, info = env.step(push)
    assert not np.array_equal(info["final_action"], info["base_action"])


@pytest.mark.parametrize(
    "mode, controller, cforce, seconds",
    [
        ("residual", None, "none", 1.0),
        ("residual", {"residual_torque": "cforce_gain", "residual_fade_rad": 0.2}, "md", 2.5),
        ("absolute", None, "none", 1.0),
    ],
)
def test_contact_latch_leaves_the_baseline_policy_alone(make_env, mode, controller, cforce, seconds):
    """The baseline's episode with the latch is the one without it, step for step."""
    without = _episode(_latch_env(make_env, 0.0, mode, controller, cforce, seconds))
    latched = _episode(_latch_env(make_env, 0.05, mode, controller, cforce, seconds))
    assert latched[-1][1]["contact_latched"] and not without[-1][1]["contact_latched"]
    assert len(without) == len(latched)
    assert all(np.array_equal(a[0], b[0]) for a, b in zip(without, latched))


def _reflex_env(make_env, reflex_gain, seconds=2.0):
    """The arm lowered onto a clamped hand (no C-force, no withdrawal), full info, with the
    reflex entry at reflex_gain (0: a 6-entry action)."""
    cfg = merge(
        scenario_config("hand_clamp", [0.0, 0.6, 0.0], [0.0, -0.2, 0.0], seconds, "residual", True, "none", "cf_vsta"),
        {"controller": {"residual_reflex_gain": reflex_gain}, "observation": {"info_level": "full"}},
    )
    return make_env(config=cfg)


def test_reflex_entry_at_zero_is_the_baseline(make_env):
    """With the reflex entry the baseline policy sends 7 zeros and its episode is the one of
    the 6-entry env, step for step."""
    plain, reflexive = _reflex_env(make_env, 0.0), _reflex_env(make_env, 0.3)
    assert reflexive.action_space.shape == (7,) and BaselinePolicy(reflexive).action(np.zeros((2, 27))).shape == (2, 7)
    a, b = _episode(plain), _episode(reflexive)
    assert a[-1][1]["peak_contact_force_n"] > 3  # it does press on the hand
    assert len(a) == len(b) and all(np.array_equal(x[0], y[0]) for x, y in zip(a, b))


def test_reflex_yields_along_the_felt_torque_and_presses_less(make_env):
    """r = 1: after a step with contact the torque command gains gain * the joint torques of
    the contact forces / max torque; the steady force on the clamped hand drops."""
    env = _reflex_env(make_env, 0.3)
    u = env.unwrapped
    env.reset(seed=0)
    yielded, forces = 0, []
    for _ in range(u.max_episode_steps):
        held = u.commander.reflex.torque_nm.copy()
        _, _, terminated, truncated, info = env.step(np.array([0, 0, 0, 0, 0, 0, 1], dtype=np.float32))
        extra = (info["final_action"][:3] - np.clip(info["base_action"][:3], -1, 1)) * u.robot.vsa.max_torque_nm
        unclipped = np.abs(info["base_action"][:3] + 0.3 * held / u.robot.vsa.max_torque_nm) < 1
        np.testing.assert_allclose(extra[unclipped], 0.3 * held[unclipped], atol=1e-9)
        yielded += bool(np.any(held != 0))
        forces.append(info["peak_contact_force_n"])
        if terminated or truncated:
            break
    assert yielded > 10
    baseline = [i["peak_contact_force_n"] for _, i in _episode(_reflex_env(make_env, 0.3))]
    # at rest tau_ext = -(tau + 0.3 tau_ext): the force is 1 / (1 + 0.3) = 0.77 of the baseline's
    assert baseline[-1] > 3 and 0.7 < forces[-1] / baseline[-1] < 0.85


def test_external_torque_balances_the_arm_at_rest_on_a_hand(make_env):
    """At rest on the clamped hand, VSA torque + contact torque = the gravity-holding torque."""
    env = _reflex_env(make_env, 0.3)
    steps = _episode(env)
    u = env.unwrapped
    q, qdot = u.robot.q, u.robot.qdot
    assert steps[-1][1]["peak_contact_force_n"] > 3 and np.abs(qdot).max() < 1e-3
    felt = u.robot.body.external_torque_nm()
    balance = u.robot.vsa.torque(q, qdot) + felt - u.robot.kinematics.gravity_torque(q)
    assert np.abs(felt[1:]).min() > 0.2  # the hand holds the arm up
    np.testing.assert_allclose(balance, 0.0, atol=0.02 * np.abs(felt).max())


def _absolute_reflex_env(make_env, reflex_gain):
    """_reflex_env's clamped hand under absolute joint-target increments at 20 Hz (the PD toward
    the tracked target, as in SoftArmHRCAbsolute-v0), with the reflex entry at reflex_gain (0: a
    3-entry action)."""
    cfg = merge(
        scenario_config("hand_clamp", [0.0, 0.6, 0.0], [0.0, -0.2, 0.0], 2.0, "absolute", True, "none", "cf_vsta"),
        {
            "controller": {"action_interface": "joint_delta", "decision_steps": 5, "residual_reflex_gain": reflex_gain},
            "observation": {"info_level": "full", "tracked_target_error": True},
        },
    )
    return make_env(config=cfg)


def test_reflex_entry_under_absolute_joint_increments_yields_and_is_off_at_zero(make_env):
    """Absolute joint_delta with the reflex entry: the baseline fills it with 0 and runs the
    3-entry env's episode step for step; the increments toward the target with r = 1 at the
    pilot's gain 0.5 settle on the clamped hand (at 1.0 they strike it again and again) and
    press less."""
    plain, reflexive = _absolute_reflex_env(make_env, 0.0), _absolute_reflex_env(make_env, 0.5)
    assert plain.action_space.shape == (3,) and reflexive.action_space.shape == (4,)
    a, b = _episode(plain), _episode(reflexive)
    assert a[-1][1]["peak_contact_force_n"] > 3  # the PD presses the arm on the hand
    assert len(a) == len(b) and all(np.array_equal(x[0], y[0]) for x, y in zip(a, b))
    env, u = reflexive, reflexive.unwrapped
    obs, _ = env.reset(seed=0)
    yielded, forces = 0, []
    for _ in range(u.max_episode_steps):
        held = u.commander.reflex.torque_nm.copy()
        step = BaselinePolicy(env).action(obs)
        step[3] = 1.0
        obs, _, terminated, truncated, info = env.step(step)
        yielded += bool(np.any(held != 0))
        forces.append(info["peak_contact_force_n"])
        if terminated or truncated:
            break
    assert yielded > 5
    assert np.ptp(forces[-10:]) < 0.1  # settled: no repeated strikes over the last 0.5 s
    # at rest the reflex cancels 0.5 of the contact torque: 1 / 1.5 = 0.67 of the force
    assert 0.6 < forces[-1] / a[-1][1]["peak_contact_force_n"] < 0.75


def test_the_latch_hands_back_to_the_baseline_without_the_reflex(make_env):
    """Once latched, the command is the baseline's: the reflex entry no longer acts."""
    cfg = merge(
        scenario_config("hand_clamp", [0.0, 0.6, 0.0], [0.0, -0.2, 0.0], 2.0, "residual", True, "none", "cf_vsta"),
        {"controller": {"residual_reflex_gain": 0.3, "contact_latch_s": 0.05}, "observation": {"info_level": "full"}},
    )
    steps = _episode(make_env(config=cfg), np.array([0, 0, 0, 0, 0, 0, 1], dtype=np.float32))
    assert steps[-1][1]["contact_latched"]
    same = [np.array_equal(i["final_action"], i["base_action"]) for _, i in steps]
    last_reflex = max(k for k, s in enumerate(same) if not s)  # the reflex acted ...
    tail = steps[last_reflex + 1 :]
    assert len(tail) > 50 and all(i["peak_contact_force_n"] > 0 for _, i in tail)  # ... then, still in contact, not


@pytest.mark.slow
def test_reflex_after_latch_keeps_yielding_on_top_of_the_baseline(make_env):
    """With controller.reflex_after_latch the latched command is the baseline's plus the
    reflex's torque (the residual's softer stiffness gone), so the arm rests on the hand with
    less force than when latched without it."""
    soft = np.array([0, 0, 0, -0.5, -0.5, -0.5, 1], dtype=np.float32)  # softer: it still lowers onto the hand
    runs = {}
    for after in (False, True):
        cfg = merge(
            scenario_config("hand_clamp", [0.0, 0.6, 0.0], [0.0, -0.2, 0.0], 2.0, "residual", True, "none", "cf_vsta"),
            {
                "controller": {"residual_reflex_gain": 0.3, "contact_latch_s": 0.05, "reflex_after_latch": after},
                "observation": {"info_level": "full"},
            },
        )
        env = make_env(config=cfg)
        u = env.unwrapped
        env.reset(seed=0)
        steps = []
        for _ in range(u.max_episode_steps):
            held = u.commander.reflex.torque_nm.copy()
            _, _, terminated, truncated, info = env.step(soft)
            steps.append((held, info))
            if terminated or truncated:
                break
        runs[after] = steps
    max_torque_nm = u.robot.vsa.max_torque_nm
    contact = np.array([i["peak_contact_force_n"] > 0 for _, i in runs[True]])
    latched_from = 1 + next(k for k in range(4, len(contact)) if contact[k - 4 : k + 1].all())  # 0.05 s unbroken
    assert runs[True][-1][1]["contact_latched"] and contact[latched_from:].all()
    before, latched = runs[True][:latched_from], runs[True][latched_from:]
    assert len(latched) > 50
    assert all(np.all(i["final_action"][3:] < i["base_action"][3:]) for _, i in before)  # the residual softens ...
    for held, i in latched:  # ... until the latch; then the baseline's stiffness, its torque + the reflex
        np.testing.assert_array_equal(i["final_action"][3:], i["base_action"][3:])
        extra = (i["final_action"][:3] - i["base_action"][:3]) * max_torque_nm
        unclipped = np.abs(i["base_action"][:3] + 0.3 * held / max_torque_nm) < 1
        np.testing.assert_allclose(extra[unclipped], 0.3 * held[unclipped], atol=1e-9)
        assert np.abs(held).max() > 1e-3
    force = {after: steps[-1][1]["peak_contact_force_n"] for after, steps in runs.items()}
    assert force[False] > 3 and force[True] < 0.9 * force[False]
