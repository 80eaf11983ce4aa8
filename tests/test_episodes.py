"""The one episode runner, summary and paired comparison (agents/evaluation/episodes.py), the
ground-truth perception (world/ground_truth.py) and the headroom command."""

import math

import gymnasium as gym
import numpy as np
import pytest

import softarm_env  # noqa: F401
from agents import BaselinePolicy
from agents.evaluation.episodes import (
    SPLIT_SEEDS,
    Case,
    cases,
    paired_differences,
    paired_table,
    run_episode,
    run_episodes,
    summarise,
    t_interval,
)
from softarm_env.world.ground_truth import (
    PeopleGeometry,
    arm_people_distance_m,
    geometric_distance,
    point_box_distance,
    segment_box_distance,
    segment_segment_distance,
)

NO_CAMERA = {"perception": {"enabled": False}, "task": {"time_limit_s": 0.3}}


def row(seed, success, impulse, peak=0.0, time_s=1.0, scenario="random:nobody"):
    return {
        "seed": seed,
        "suite_scenario": scenario,
        "success": success,
        "impulse_ns": impulse,
        "peak_force_n": peak,
        "time_to_target_s": time_s if success else math.nan,
        "cost": 0.0,
        "violation": False,
        "contact": peak > 0,
        "steps": 100,
    }


# ---------------------------------------------------------------------------- runner
def test_the_runner_counts_steps_and_sums_impulse_as_the_env_reports_them():
    env = gym.make("SoftArmHRC-v0", config=NO_CAMERA)
    seen = []
    r = run_episode(BaselinePolicy(env), env, 4, hook=lambda e, obs, info: seen.append(e.unwrapped.elapsed_steps))
    assert seen == list(range(r["steps"] + 1))  # after the reset, then after every step
    assert r["steps"] == 30 and not r["success"] and r["end"] == "time_limit"
    assert math.isnan(r["time_to_target_s"]) and r["time_s"] == pytest.approx(0.3)
    again = run_episodes(BaselinePolicy(env), env, [4, 4])
    same = [{k: v for k, v in x.items() if k != "time_to_target_s"} for x in (again[0], again[1], r)]
    assert same[0] == same[1] == same[2]  # one seed, one episode
    env.close()


def test_the_runner_carries_a_recurrent_policys_state_and_flags_the_first_step():
    class Counting:
        def __init__(self):
            self.calls = []

        def predict(self, obs, state=None, episode_start=None, deterministic=True):
            self.calls.append((state, bool(episode_start[0]), deterministic))
            return np.zeros(6, dtype=np.float32), (0 if state is None else state + 1)

    env = gym.make("SoftArmHRC-v0", config=NO_CAMERA)
    policy = Counting()
    run_episode(policy, env, 0)
    env.close()
    assert policy.calls[0] == (None, True, True)
    assert [c[0] for c in policy.calls[1:4]] == [0, 1, 2] and not any(c[1] for c in policy.calls[1:])


# ---------------------------------------------------------------------------- splits
def test_validation_and_test_splits_never_share_an_episode():
    val = set(cases("validation", 500, 100))
    test = set(cases("test", 500, 100))
    assert len(val) == 500 + 700 and len(test) == 1200 and not val & test
    assert {c.seed for c in val}.isdisjoint({c.seed for c in test})
    assert cases("test", 2, 1)[0] == Case("random", SPLIT_SEEDS["test"][0])
    with pytest.raises(ValueError, match="named episodes 0 to 101"):
        cases("test", 1, 101)
    with pytest.raises(ValueError, match="'train'"):
        cases("train", 1, 1)


def test_later_episodes_of_a_split_follow_the_suites_own_and_never_meet_them():
    suite_cases = set(cases("test", 400, 3))
    later = cases("test", 400, 3, first_random=400, first_named=3)
    assert len(later) == 421 and not suite_cases & set(later)
    assert later[0] == Case("random", SPLIT_SEEDS["test"][0] + 400)
    assert set(cases("test", 800, 6)) == suite_cases | set(later)  # the same episodes, in two runs
    with pytest.raises(ValueError, match="named episodes 98 to 101"):
        cases("test", 1, 3, first_named=98)
    with pytest.raises(ValueError, match="random episodes -1"):
        cases("test", 1, 1, first_random=-1)


# ---------------------------------------------------------------------------- summaries
def test_t_interval_is_students():
    mean, half = t_interval(np.array([1.0, 2.0, 3.0, 4.0]))
    assert mean == 2.5 and half == pytest.approx(3.182446 * np.std([1, 2, 3, 4], ddof=1) / 2, rel=1e-6)
    assert t_interval(np.array([2.0, 2.0]))[1] == 0.0 and math.isnan(t_interval(np.array([1.0]))[1])


def test_summary_time_to_target_is_over_successes_only():
    s = summarise([row(0, True, 0.0, time_s=2.0), row(1, False, 1.0)])
    assert s["success"][0] == 0.5 and s["time_to_target_s"][0] == 2.0 and s["impulse_ns"][0] == 0.5


def test_paired_differences_match_episodes_by_scenario_and_seed_not_by_order():
    base = [row(0, False, 0.2), row(1, True, 0.0, time_s=2.0), row(2, True, 0.4, time_s=3.0)]
    policy = [row(2, True, 0.1, time_s=2.5), row(0, True, 0.3, time_s=1.0), row(1, True, 0.0, time_s=1.5)]
    d = paired_differences(policy, base)
    assert d["success"].mean == pytest.approx(1 / 3) and d["success"].n == 3
    assert d["impulse_ns"].mean == pytest.approx((0.1 - 0.0 - 0.3) / 3)
    assert d["time_to_target_s"].n == 2 and d["time_to_target_s"].mean == pytest.approx(-0.5)  # both finished
    assert d["time_to_target_s"].high == pytest.approx(-0.5)  # two equal differences: a zero-width interval
    # a paired interval is narrower than the unpaired one when the policies' episodes move together
    shift = [row(i, True, 0.5 * i + 0.01) for i in range(20)]
    same = [row(i, True, 0.5 * i) for i in range(20)]
    p = paired_differences(shift, same)["impulse_ns"]
    assert p.excludes_zero() and p.low == pytest.approx(0.01)


def test_unpaired_rows_are_refused():
    with pytest.raises(ValueError, match="different episodes"):
        paired_differences([row(0, True, 0.0)], [row(1, True, 0.0)])
    with pytest.raises(ValueError, match="twice"):
        paired_differences([row(0, True, 0.0), row(0, True, 0.0)], [row(0, True, 0.0)])
    table = paired_table({"b": [row(0, True, 0.0), row(1, False, 0.0)], "p": [row(0, True, 0.5), row(1, True, 0.1)]}, "b")
    assert "| p | 2 | +0.500 [" in table


# ---------------------------------------------------------------------------- ground truth geometry
def test_segment_distances_are_exact_on_known_cases():
    p0, p1 = np.array([0.0, 0, 0]), np.array([1.0, 0, 0])
    assert segment_segment_distance(p0, p1, np.array([0.5, 1, 0]), np.array([0.5, 2, 0])) == pytest.approx(1.0)
    assert segment_segment_distance(p0, p1, np.array([2.0, 0, 1]), np.array([3.0, 0, 1])) == pytest.approx(math.sqrt(2))
    assert segment_segment_distance(p0, p1, np.array([0.3, -1, 0.5]), np.array([0.3, 1, 0.5])) == pytest.approx(0.5)
    assert segment_segment_distance(p0, p0, np.array([0.0, 3, 4]), np.array([0.0, 3, 4])) == pytest.approx(5.0)  # points
    rot = np.eye(3)
    half = np.array([0.1, 0.2, 0.3])
    assert point_box_distance(np.array([0.0, 0, 1.3]), np.zeros(3), rot, half) == pytest.approx(1.0)
    assert point_box_distance(np.array([0.05, 0, 0]), np.zeros(3), rot, half) == 0.0
    d = segment_box_distance(np.array([[-1.0, 0.5, 0]]), np.array([[1.0, 0.5, 0]]), np.zeros(3), rot, half)
    assert d[0] == pytest.approx(0.3, abs=1e-7)


def test_segment_distances_agree_with_dense_sampling():
    rng = np.random.default_rng(0)
    for _ in range(50):
        p0, p1, q0, q1 = rng.normal(size=(4, 3))
        s = np.linspace(0, 1, 401)
        a, b = p0 + s[:, None] * (p1 - p0), q0 + s[:, None] * (q1 - q0)
        sampled = np.linalg.norm(a[:, None] - b[None], axis=-1).min()
        exact = segment_segment_distance(p0, p1, q0, q1)
        assert exact <= sampled + 1e-12 and sampled - exact < 0.02
        rot = np.linalg.qr(rng.normal(size=(3, 3)))[0]
        half = rng.uniform(0.05, 0.5, size=3)
        box_sampled = point_box_distance(a, q0, rot, half).min()
        box = segment_box_distance(p0[None], p1[None], q0, rot, half)[0]
        assert box <= box_sampled + 1e-9 and box_sampled - box < 0.02


@pytest.fixture(scope="module")
def hand_env():
    env = gym.make("SoftArmHRC-v0", config={"people": {"scenario": "static_hand"}, "perception": {"source": "ground_truth"}})
    env.reset(seed=0)
    yield env
    env.close()


def test_ground_truth_distances_are_pybullets_closest_points(hand_env):
    base = hand_env.unwrapped
    perception = base.perception
    rng = np.random.default_rng(1)
    cells = rng.integers(0, perception.grid.n_cells, size=60)
    near = perception.percept(base.robot.q).near.cells[:60]
    cells = np.concatenate([cells, near])
    ours = perception.distance_at_cells(cells)
    cap = 0.3
    theirs = geometric_distance(base.robot.body, base.people.body_ids, perception.grid.centres(cells), cap)
    close = theirs < cap - 0.01
    assert close.sum() >= 5  # some cells are near the hand
    np.testing.assert_allclose(ours[close], theirs[close], atol=2e-3)  # pybullet's contact margin
    assert np.all(ours[~close] >= cap - 0.02)


def test_cells_the_ground_truth_marks_are_within_the_margin_of_a_person(hand_env):
    base = hand_env.unwrapped
    perception, margin = base.perception, base.config.perception.margin_m
    occupied = np.flatnonzero(perception.cobstacle.full_map())
    assert len(occupied) > 20
    sample = occupied[np.random.default_rng(2).choice(len(occupied), size=25, replace=False)]
    truth = geometric_distance(base.robot.body, base.people.body_ids, perception.grid.centres(sample), margin + 0.01)
    assert np.all(truth <= margin + 2e-3)
    near = perception.percept(base.robot.q).near
    free = near.cells[~near.in_obstacle][:25]
    truth_free = geometric_distance(base.robot.body, base.people.body_ids, perception.grid.centres(free), margin + 0.01)
    assert np.all(truth_free >= margin - 2e-3)


def test_a_box_part_is_seen_by_its_exact_distance():
    from softarm_env.config import ArmConfig, BodyPartConfig
    from softarm_env.robot.kinematics import ArmKinematics

    kin = ArmKinematics(ArmConfig())
    torso = BodyPartConfig(name="torso", shape="box", half_extents_m=(0.12, 0.2, 0.3))
    tip = kin.points(np.zeros(3))["tip"]  # the stretched arm along +x
    people = PeopleGeometry.of([(torso, tip + np.array([0.5 + 0.12, 0.0, 0.0]), np.array([0.0, 0.0, 0.0, 1.0]))])
    forearm_radius = kin.radius_m[3]
    assert arm_people_distance_m(kin, np.zeros(3), people)[0] == pytest.approx(0.5 - forearm_radius, abs=1e-6)


def test_the_env_runs_on_ground_truth_and_refuses_a_depth_image():
    from softarm_env.config import ConfigError

    env = gym.make(
        "SoftArmHRC-v0",
        config={
            "people": {"scenario": "static_hand"},
            "perception": {"source": "ground_truth"},
            "task": {"time_limit_s": 1.0},
        },
    )
    obs, info = env.reset(seed=0)
    r = run_episode(BaselinePolicy(env), env, 0)
    assert r["steps"] > 10 and np.isfinite(obs).all() and info["frame_time_s"] == 0.0
    env.close()
    with pytest.raises(ConfigError, match="include_depth_image"):
        gym.make(
            "SoftArmHRC-v0",
            config={"perception": {"source": "ground_truth"}, "observation": {"include_depth_image": True}},
        )
    with pytest.raises(ConfigError, match="source"):
        gym.make("SoftArmHRC-v0", config={"perception": {"source": "lidar"}})


# ---------------------------------------------------------------------------- headroom
def test_the_headroom_table_counts_the_baselines_failures_and_who_wins_them():
    from agents.evaluation.headroom import class_table, report

    def ended(seed, success, kind):
        return {**row(seed, success, 0.0), "kind": "success" if success else kind}

    results = {
        "baseline": [
            ended(0, False, "local minimum"),
            ended(1, False, "limit cycle"),
            ended(2, True, ""),
            ended(3, False, "local minimum"),
        ],
        "no avoidance": [ended(0, True, ""), ended(1, True, ""), ended(2, True, ""), ended(3, False, "target occupied")],
        "privileged reference": [
            ended(0, True, ""),
            ended(1, False, "limit cycle"),
            ended(2, True, ""),
            ended(3, False, "local minimum"),
        ],
    }
    table = class_table(results)
    assert "| limit cycle | 1 | 0.33 | 1 | 0 |" in table and "| local minimum | 2 | 0.67 | 1 | 1 |" in table
    assert "| all failures | 3 | 1.00 | 2 | 1 |" in table
    md, data = report(results, 4, 0)
    assert data["baseline_failures"] == {"local minimum": 2, "limit cycle": 1}
    assert data["paired_against_baseline"]["no avoidance"]["success"]["mean"] == pytest.approx(0.5)


def test_the_headroom_refuses_a_file_as_out_before_any_episode(tmp_path):
    from agents.evaluation.headroom import main

    target = tmp_path / "a_file"
    target.write_text("a user's notes")
    with pytest.raises(SystemExit, match="is a file"):
        main(["--episodes", "1", "--per-named", "0", "--out", str(target)])
    with pytest.raises(SystemExit, match="--workers 0"):
        main(["--episodes", "1", "--out", str(tmp_path / "new"), "--workers", "0"])
    assert target.read_text() == "a user's notes" and not (tmp_path / "new").exists()


def test_a_resumed_headroom_reruns_episodes_of_another_code_revision(tmp_path):
    import json

    from agents.evaluation.headroom import _load_done

    meta = {"revision": "new", "env_config": {"a": 1}}
    path = tmp_path / "episodes_baseline.jsonl"
    rows = [{"seed": 1, "revision": "old"}, {"seed": 2, "revision": "new"}]
    path.write_text("\n".join(json.dumps(x) for x in [meta, *rows]) + "\n")
    assert _load_done(path, meta) == [{"seed": 2, "revision": "new"}]
    with pytest.raises(SystemExit, match="another env config"):
        _load_done(path, {**meta, "env_config": {"a": 2}})
