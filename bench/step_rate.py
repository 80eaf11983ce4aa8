"""Env steps per second of SoftArmHRC-v0 next to a raw pybullet loop of the same arm.

    python bench/step_rate.py [--steps 3000]

The raw loop (the floor) runs the same arm, substeps and per-substep torque re-application
with a constant torque and no Python model: what any env on this arm must pay.
"""

from __future__ import annotations

import argparse
import sys
import time

import gymnasium as gym
import numpy as np
import pybullet as pb

import softarm_env  # noqa: F401
from softarm_env.arm import SoftArm
from softarm_env.config import EnvConfig
from softarm_env.sim import PhysicsClient


def env_rate(steps: int) -> float:
    env = gym.make("SoftArmHRC-v0")
    env.action_space.seed(0)
    env.reset(seed=0)
    actions = [env.action_space.sample() for _ in range(steps)]
    t0 = time.perf_counter()
    for a in actions:
        *_, terminated, truncated, _ = env.step(a)
        if terminated or truncated:
            env.reset()
    rate = steps / (time.perf_counter() - t0)
    env.close()
    return rate


def raw_rate(steps: int) -> float:
    cfg = EnvConfig()
    sim = PhysicsClient(cfg.sim.physics_dt_s, cfg.sim.gravity_m_per_s2, cfg.sim.solver_iterations)
    arm = SoftArm(sim, cfg.arm)
    arm.reset(np.array([0.0, 0.5, 0.0]))
    idx, body, cid = arm.joint_indices, arm.body_id, sim.id
    torque = [0.0, 3.0, 1.0]
    t0 = time.perf_counter()
    for _ in range(steps):
        for _ in range(cfg.sim.substeps):
            pb.getJointStates(body, idx, physicsClientId=cid)
            pb.setJointMotorControlArray(body, idx, pb.TORQUE_CONTROL, forces=torque, physicsClientId=cid)
            pb.stepSimulation(physicsClientId=cid)
    rate = steps / (time.perf_counter() - t0)
    sim.close()
    return rate


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--steps", type=int, default=3000)
    args = parser.parse_args()
    raw = raw_rate(args.steps)
    env = env_rate(args.steps)
    print(f"{'loop':<34} {'steps/s':>10} {'x floor':>8}")
    print(f"{'raw pybullet (floor)':<34} {raw:>10.0f} {1.0:>8.2f}")
    print(f"{'SoftArmHRC-v0, random actions':<34} {env:>10.0f} {raw / env:>8.2f}")
    print(f"control step = {EnvConfig().sim.substeps} physics substeps; "
          f"reproduce: python {' '.join(sys.argv)}")


if __name__ == "__main__":
    main()
