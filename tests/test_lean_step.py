"""observation.info_level: "minimal" leaves the command and actuator arrays out of a step's
info and changes nothing else."""

from __future__ import annotations

import gymnasium as gym
import numpy as np

import softarm_env  # noqa: F401

COMMAND_KEYS = {
    "base_action",
    "final_action",
    "cforce_nm",
    "base_torque_nm",
    "base_stiffness_fraction",
    "torque_command_nm",
    "stiffness_command_nm_per_rad",
    "torque_saturated",
    "stiffness_nm_per_rad",
    "pressures_pa",
}
# what training, the suite and the cost convention read (agents/evaluation/episodes.py, agents/training/run.py)
READ_BY_AGENTS = {"cost", "impulse_ns", "peak_contact_force_n", "is_success", "distance_to_target_rad", "cartesian_distance_m"}


def test_minimal_info_is_the_full_info_without_the_command_keys():
    cfg = {"people": {"scenario": "random_waypoints"}, "task": {"time_limit_s": 0.3}}
    full = gym.make("SoftArmHRC-v0", config=cfg)
    lean = gym.make("SoftArmHRC-v0", config={**cfg, "observation": {"info_level": "minimal"}})
    try:
        rng = np.random.default_rng(0)
        obs_f, _ = full.reset(seed=4)
        obs_l, _ = lean.reset(seed=4)
        np.testing.assert_array_equal(obs_f, obs_l)
        ended = False
        for _ in range(40):
            a = rng.uniform(-1, 1, size=full.action_space.shape)
            obs_f, r_f, term_f, trunc_f, info_f = full.step(a)
            obs_l, r_l, term_l, trunc_l, info_l = lean.step(a)
            np.testing.assert_array_equal(obs_f, obs_l)
            assert (r_f, term_f, trunc_f) == (r_l, term_l, trunc_l)
            assert COMMAND_KEYS <= set(info_f) and not COMMAND_KEYS & set(info_l)
            assert READ_BY_AGENTS <= set(info_l)
            assert set(info_f) - COMMAND_KEYS == set(info_l)
            for k, v in info_l.items():
                np.testing.assert_equal(v, info_f[k])
            if term_f or trunc_f:
                ended = True
                assert "episode_impact" in info_l and "truncation_reason" in info_l
                break
        assert ended
    finally:
        full.close()
        lean.close()
