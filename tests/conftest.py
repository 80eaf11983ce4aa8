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
from softarm_env.sim import PhysicsClient


def pytest_addoption(parser):
    parser.addoption(
        "--torque-jitter",
        type=float,
        default=0.0,
        help="perturb every joint torque by a relative JITTER (for example 1e-9), a fixed function of its bits: "
        "another CPU's arithmetic, to find tests whose outcome hinges on this machine's (docs/numerics.md)",
    )


def jittered_torques(torque_nm, jitter: float) -> list[float]:
    """torque * (1 + jitter * h), h in [-1, 1) a hash of the torque's bits: deterministic
    (the same seed still gives the same episode), but not this machine's numbers."""
    bits = np.asarray(torque_nm, dtype=np.float64).view(np.uint64)
    h = ((bits * np.uint64(0x9E3779B97F4A7C15)) >> np.uint64(11)).astype(np.float64) / 2.0**52 - 1.0
    return [float(t) for t in np.asarray(torque_nm, dtype=np.float64) * (1.0 + jitter * h)]


@pytest.fixture(autouse=True)
def _torque_jitter(request, monkeypatch):
    """With --torque-jitter, every torque sent to pybullet carries a small relative error,
    as on a CPU whose last bits differ; a test that still passes does not hinge on them."""
    jitter = request.config.getoption("--torque-jitter")
    if jitter == 0.0:
        return
    original = PhysicsClient.set_joint_torques

    def jittered(self, body, joints, torque_nm):
        original(self, body, joints, jittered_torques(torque_nm, jitter))

    monkeypatch.setattr(PhysicsClient, "set_joint_torques", jittered)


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
