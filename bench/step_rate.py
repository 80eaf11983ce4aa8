"""Env steps per second of SoftArmHRC-v0, per pipeline stage, next to the raw physics floor
and (if installed) panda-gym's PandaReach-v3, all in one run.

    python bench/step_rate.py [--steps 2000]

The floor runs the same arm, substeps and per-substep torque re-application with a
constant torque and no Python model: what any env on this arm must pay. Stage times are
measured inside the "everything on" env by timing its components' methods.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections import defaultdict

import gymnasium as gym
import numpy as np
import pybullet as pb
from steptimer import timed_steps  # bench/, beside this script

import softarm_env  # noqa: F401
from softarm_env.config import EnvConfig
from softarm_env.robot import ArmBody
from softarm_env.sim import PhysicsClient


def env_rate(steps: int, timed_stages: bool = False, **make_kwargs):
    env = gym.make("SoftArmHRC-v0", **make_kwargs)
    stages: dict[str, float] = defaultdict(float)
    base = env.unwrapped
    if timed_stages:

        def timed(obj, name, label):
            fn = getattr(obj, name)

            def wrapper(*args, **kwargs):
                t0 = time.perf_counter()
                out = fn(*args, **kwargs)
                stages[label] += time.perf_counter() - t0
                return out

            setattr(obj, name, wrapper)

        timed(base.robot, "run_control_step", "physics substeps (VSA torque, pybullet, contacts)")
        if base.perception is not None:
            timed(base.perception, "maybe_capture", "cameras (render, noise, O_DM)")
            timed(base.perception, "percept", "C-obstacle near q + distances")
        timed(base.base_controller, "command", "baseline controller (C-force, VST, Arimoto)")
    env.action_space.seed(0)
    env.reset(seed=0)
    actions = [env.action_space.sample() for _ in range(steps)]
    for s in stages:
        stages[s] = 0.0
    total = timed_steps(env, actions)
    env.close()
    return steps / total, {k: v / steps for k, v in stages.items()}, total / steps


def raw_rate(steps: int) -> float:
    cfg = EnvConfig()
    sim = PhysicsClient(cfg.sim.physics_dt_s, cfg.sim.gravity_m_per_s2, cfg.sim.solver_iterations)
    arm = ArmBody(sim, cfg.arm, cfg.sim.lateral_friction)
    arm.reset(np.array([0.0, 0.5, 0.0]))
    idx, body, cid = arm.joint_indices, arm.body_id, sim.client._client
    torque = [0.0, 3.0, 1.0]
    t0 = time.perf_counter()
    for _ in range(steps):  # the bare pybullet calls, no wrapper: the floor
        for _ in range(cfg.sim.substeps):
            pb.getJointStates(body, idx, physicsClientId=cid)
            pb.setJointMotorControlArray(body, idx, pb.TORQUE_CONTROL, forces=torque, physicsClientId=cid)
            pb.stepSimulation(physicsClientId=cid)
    rate = steps / (time.perf_counter() - t0)
    sim.close()
    return rate


def panda_rate(steps: int) -> float | None:
    try:
        import panda_gym  # noqa: F401
    except ImportError:
        return None
    env = gym.make("PandaReach-v3")
    env.action_space.seed(0)
    env.reset(seed=0)
    rate = steps / timed_steps(env, [env.action_space.sample() for _ in range(steps)])
    env.close()
    return rate


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--steps", type=int, default=2000)
    args = parser.parse_args()
    n = args.steps
    people = {"people": {"scenario": "random_waypoints"}}
    one_camera = {"perception": {"cameras": [{}]}}
    raw = raw_rate(n)
    rows = [("raw pybullet, same arm and substeps (floor)", raw)]
    rows.append(("no perception, no people", env_rate(n, config={"perception": {"enabled": False}})[0]))
    rows.append(("default config (2 cameras, nobody in view)", env_rate(n)[0]))
    rows.append(("1 camera, a person moving (random_waypoints)", env_rate(n, config={**people, **one_camera})[0]))
    full_rate, stages, per_step = env_rate(n, timed_stages=True, config=people)
    rows.append(("everything on: 2 cameras, a person moving", full_rate))
    panda = panda_rate(n)
    print(f"{'configuration':<48} {'steps/s':>9} {'x floor':>8}")
    for name, rate in rows:
        print(f"{name:<48} {rate:>9.0f} {raw / rate:>8.2f}")
    if panda is None:
        print(f"{'PandaReach-v3':<48} {'(panda-gym not installed)':>18}")
    else:
        print(f"{'PandaReach-v3 (panda-gym)':<48} {panda:>9.0f} {raw / panda:>8.2f}")
        print(f"everything on / PandaReach-v3 = {full_rate / panda:.2f}")
    print(f"\nper-stage time, everything on ({per_step * 1e3:.3f} ms per step):")
    for name, t in stages.items():
        print(f"  {name:<52} {t * 1e3:>7.3f} ms {100 * t / per_step:>5.1f} %")
    rest = per_step - sum(stages.values())
    print(
        f"  {'rest (action, allocation, observation, reward, info)':<52} {rest * 1e3:>7.3f} ms {100 * rest / per_step:>5.1f} %"
    )
    print(f"\nreproduce: python {' '.join(sys.argv)}")


if __name__ == "__main__":
    main()
