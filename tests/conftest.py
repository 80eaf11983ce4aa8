import os
import tempfile

# Depth tables built by the tests go to a throw-away cache, never the user's.
os.environ.setdefault("SOFTARM_HRC_CACHE", tempfile.mkdtemp(prefix="softarm-hrc-test-cache-"))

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
