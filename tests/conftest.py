import os
from pathlib import Path

# Depth tables built by the tests go to one cache of the tests' own, never the user's: in
# pytest's cache folder of this clone, reused by the next run (a stale table is rebuilt).
os.environ.setdefault("SOFTARM_HRC_CACHE", str(Path(__file__).resolve().parents[1] / ".pytest_cache" / "softarm-depth-tables"))

import gymnasium as gym
import numpy as np
import pybullet as pb
import pytest

import softarm_env  # noqa: F401  (registers the ids)


def connected_clients() -> int:
    """How many pybullet physics clients are connected in this process."""
    return sum(pb.isConnected(physicsClientId=i) for i in range(256))


@pytest.fixture
def make_env():
    envs = []

    def _make(**kwargs):
        env = gym.make("SoftArmHRC-v0", **kwargs)
        envs.append(env)
        return env

    yield _make
    for env in envs:
        env.close()


def rollout(env, actions, seed):
    obs, _ = env.reset(seed=seed)
    out = [obs]
    for a in actions:
        obs, reward, terminated, truncated, info = env.step(a)
        out.append(np.append(obs, reward))
        if terminated or truncated:
            break
    return out
