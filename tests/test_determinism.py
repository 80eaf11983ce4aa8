"""Determinism as the package defines it (docs/numerics.md): on one machine the same seed
gives the same episode bit for bit, within a process (also after other episodes, and on a
reused env) and across processes. Recordings from other machines are compared within a
tolerance instead (test_structure.py)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from reference_episodes import digest, run

import softarm_env  # noqa: F401

TESTS = Path(__file__).resolve().parent
# a person between random waypoints seen by both cameras, random actions; a fast hand that
# hits the arm at step 52 (contacts and the person's withdrawal)
SHORT = {
    "waypoints": ({"people": {"scenario": "random_waypoints"}}, 9, 15, "random"),
    "contact": (
        {
            "people": {"scenario": "hand_approach_fast"},
            "task": {"start_rad": [0.0, 0.3, 0.0], "target_rad": [0.0, 0.3, 0.0], "terminate_on_success": False},
        },
        0,
        60,
        "zero",
    ),
}


def short_episodes(names: str) -> str:
    """Digest of the SHORT episodes named (comma-separated)."""
    return digest({k: v for name in names.split(",") for k, v in run(name, *SHORT[name]).items()})


def _here_and_in_another_process(names: str) -> tuple[str, str]:
    """short_episodes(names) in this process and in a child started at the same time."""
    code = f"import sys; sys.path.insert(0, {str(TESTS)!r}); from test_determinism import short_episodes; print(short_episodes({names!r}))"
    env = {**os.environ, "PYTHONHASHSEED": "12345"}  # another hash seed: no dependence on set or dict order
    child = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    try:
        here = short_episodes(names)
        out, err = child.communicate(timeout=300)
    finally:
        child.kill()
    assert child.returncode == 0, err
    return here, out.split()[-1]


@pytest.mark.slow
def test_the_same_seed_gives_the_same_episode_bit_for_bit_in_one_process():
    first = run("waypoints", *SHORT["waypoints"])
    run("other", {"people": {"scenario": "reach_and_retreat"}}, 4, 10, "random")  # nothing carries over
    again = run("waypoints", *SHORT["waypoints"])
    assert digest(first) == digest(again)
    config, seed, steps, kind = SHORT["waypoints"]
    assert digest(first) != digest(run("waypoints", config, seed + 1, steps, kind))  # the digest sees a change


def test_a_reused_env_replays_a_seed_bit_for_bit():
    env = gym.make("SoftArmHRC-v0", config={"people": {"scenario": "random_waypoints"}})
    actions = np.random.default_rng(0).uniform(-1, 1, (20, 6)).astype(np.float32)

    def episode() -> bytes:
        obs, _ = env.reset(seed=11)
        rows = [obs]
        for action in actions:
            obs, reward, *_ = env.step(action)
            rows += [obs, np.array([reward], dtype=np.float32)]
        return np.concatenate(rows).tobytes()

    first = episode()
    env.reset(seed=3)
    env.step(actions[0])
    assert episode() == first
    env.close()


def test_the_same_seed_gives_the_same_episode_bit_for_bit_in_another_process():
    here, there = _here_and_in_another_process("waypoints")
    assert here == there


@pytest.mark.slow
def test_contacts_are_the_same_bit_for_bit_in_another_process():
    here, there = _here_and_in_another_process("contact")
    assert here == there
