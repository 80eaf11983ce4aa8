"""The training distribution of people: every kind is drawn, draws are seeded, parts a
scenario does not use are out of the cameras' range, and the same seed gives the same
episode."""

from collections import Counter

import numpy as np
import pytest

from softarm_env.config import RandomPeopleConfig, load_config
from softarm_env.names import SCENARIO_KINDS
from softarm_env.world import ScenarioGenerator
from softarm_env.world.people import PARKED_M


def test_every_kind_is_drawn_with_its_weight_and_draws_are_seeded():
    gen = ScenarioGenerator(RandomPeopleConfig())
    kinds = Counter(gen.sample(np.random.default_rng(s))[0] for s in range(400))
    assert set(kinds) == set(SCENARIO_KINDS)
    weights = dict(zip(SCENARIO_KINDS, RandomPeopleConfig().kind_weights))
    for kind, n in kinds.items():
        assert abs(n / 400 - weights[kind]) < 0.08, (kind, n)
    a = gen.sample(np.random.default_rng(5))
    assert a == gen.sample(np.random.default_rng(5))
    speeds = [
        p.motion.speed_m_per_s
        for _, sc in (gen.sample(np.random.default_rng(s)) for s in range(200))
        for p in sc.people
        if p.motion.kind != "static"
    ]
    assert 0.1 <= min(speeds) and max(speeds) <= 2.0 and max(speeds) - min(speeds) > 1.0


def test_random_scenarios_in_the_env(make_env):
    env = make_env(config={"people": {"scenario": "random"}, "task": {"time_limit_s": 0.2}})
    base = env.unwrapped
    seen = set()
    for seed in range(12):
        _, info = env.reset(seed=seed)
        seen.add(info["scenario"])
        used = set(base.people.body_ids)
        for body in base.people.part_of_body:  # unused parts wait out of range
            pos = base.sim.client.getBasePositionAndOrientation(body)[0]
            if body not in used:
                np.testing.assert_allclose(pos, PARKED_M)
            else:
                assert pos[2] > -1.0
        for _ in range(5):
            env.step(np.zeros(6, dtype=np.float32))
    assert len(seen) >= 3
    # the same seed, the same scenario and episode
    a = [env.reset(seed=3)[0]] + [env.step(np.zeros(6, dtype=np.float32))[0] for _ in range(10)]
    b = [env.reset(seed=3)[0]] + [env.step(np.zeros(6, dtype=np.float32))[0] for _ in range(10)]
    for x, y in zip(a, b):
        np.testing.assert_array_equal(x, y)


def test_distribution_is_validated():
    with pytest.raises(Exception, match="speed_m_per_s"):
        load_config({"people": {"random": {"speed_m_per_s": [2.0, 1.0]}}})
    with pytest.raises(Exception, match="kind_weights"):
        load_config({"people": {"random": {"kind_weights": [0, 0, 0, 0, 0]}}})


def test_hands_aim_at_the_arms_path_with_the_configured_probability():
    cfg = RandomPeopleConfig(kind_weights=(1.0, 0.0, 0.0, 0.0, 0.0), aim_at_arm_probability=1.0, aim_offset_m=0.1)
    gen = ScenarioGenerator(cfg)
    arm = np.array([[0.3, 0.0, 0.5], [0.5, 0.2, 0.4]])
    for seed in range(30):
        kind, sc = gen.sample(np.random.default_rng(seed), arm)
        person = sc.people[0]
        # the hand's point: where the moving shoulder ends, shifted back by the wrist offset
        reach = np.asarray(person.motion.end_m) - (np.asarray(person.shoulder_m) - np.asarray(person.wrist_m))
        assert kind == "hand_approach"
        assert np.min(np.linalg.norm(arm - reach, axis=1)) <= 0.1 + 1e-9, seed

    def aimed_share(probability):
        g = ScenarioGenerator(
            RandomPeopleConfig(kind_weights=(1.0, 0.0, 0.0, 0.0, 0.0), aim_at_arm_probability=probability, aim_offset_m=0.1)
        )
        people = [g.sample(np.random.default_rng(s), arm)[1].people[0] for s in range(300)]
        reach = [np.asarray(p.motion.end_m) - np.asarray(p.shoulder_m) + np.asarray(p.wrist_m) for p in people]
        return np.mean([np.min(np.linalg.norm(arm - r, axis=1)) <= 0.1 + 1e-9 for r in reach])

    assert aimed_share(0.0) < 0.05  # box points only (rarely within 0.1 m of the arm by chance)
    assert abs(aimed_share(0.7) - 0.7) < 0.1
