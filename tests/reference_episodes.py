"""Episodes recorded before a refactor, replayed after it: the same seed and actions must
give the same episode bit for bit.

    python tests/reference_episodes.py --write    # record (only when a change of
                                                  # behaviour is intended; say so in the commit)

Only the public API is used (gym.make, reset, step), so the recording does not depend on
the env's insides.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import gymnasium as gym
import numpy as np

import softarm_env  # noqa: F401

PATH = Path(__file__).resolve().parent / "data" / "reference_episodes.npz"
INFO_KEYS = ("impulse_ns", "peak_contact_force_n", "cforce_nm", "final_action", "d_min_m", "cartesian_distance_m")
# name -> (config, seed, steps, action kind)
CASES = {
    "default_random": ({}, 3, 300, "random"),
    "moving_person_two_cameras_random": ({"people": {"scenario": "random_waypoints"}}, 9, 300, "random"),
    "moving_person_baseline": ({"people": {"scenario": "reach_and_retreat"}}, 2, 400, "zero"),
    "fast_hand_contact_baseline": (
        {
            "people": {"scenario": "hand_approach_fast"},
            "task": {"start_rad": [0.0, 0.3, 0.0], "target_rad": [0.0, 0.3, 0.0], "terminate_on_success": False},
        },
        0,
        250,
        "zero",
    ),
    "clamp_on_table_baseline": (
        {
            "people": {"scenario": "hand_clamp"},
            "task": {"start_rad": [0.0, 0.6, 0.0], "target_rad": [0.0, -0.2, 0.0], "terminate_on_success": False},
        },
        0,
        250,
        "zero",
    ),
}


def record(name: str) -> dict[str, np.ndarray]:
    config, seed, steps, kind = CASES[name]
    env = gym.make("SoftArmHRC-v0", config=config)
    rng = np.random.default_rng(seed)
    obs, _ = env.reset(seed=seed)
    rows = {"obs": [obs], "reward": [], "done": []}
    rows.update({k: [] for k in INFO_KEYS})
    for _ in range(steps):
        action = (rng.uniform(-1, 1, size=6) if kind == "random" else np.zeros(6)).astype(np.float32)
        obs, reward, terminated, truncated, info = env.step(action)
        rows["obs"].append(obs)
        rows["reward"].append(reward)
        rows["done"].append([terminated, truncated])
        for k in INFO_KEYS:
            rows[k].append(np.asarray(info[k], dtype=np.float64))
        if terminated or truncated:
            obs, _ = env.reset()
            rows["obs"].append(obs)
    env.close()
    return {f"{name}/{k}": np.asarray(v) for k, v in rows.items()}


def record_all() -> dict[str, np.ndarray]:
    out: dict[str, np.ndarray] = {}
    for name in CASES:
        out.update(record(name))
    return out


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--write", action="store_true")
    args = parser.parse_args()
    data = record_all()
    if args.write:
        PATH.parent.mkdir(parents=True, exist_ok=True)
        np.savez_compressed(PATH, **data)
        print(f"wrote {PATH} ({PATH.stat().st_size} bytes)")
    else:
        ref = np.load(PATH)
        bad = [k for k in data if not np.array_equal(data[k], ref[k])]
        print("identical" if not bad else f"differs: {bad}")
