"""Env steps per second of SoftArmHRC-v0, per pipeline stage, next to the raw physics floor
and (if installed) panda-gym's PandaReach-v3, all in one run.

    python bench/step_rate.py [--steps 3000] [--rounds 6]

The floor runs the same arm, substeps and per-substep torque re-application with a
constant torque and no Python model: what any env on this arm must pay. Stage times are
measured inside the "everything on" env by timing its components' methods.

"Everything on", the same env without perception, and PandaReach-v3 are timed in turns, --rounds chunks of --steps / rounds
steps each, so that a busy spell on a shared machine slows both alike; the ratio is that of
their total times, with the range of the per-round ratios.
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

PEOPLE = {"people": {"scenario": "random_waypoints"}}
DRIVEN = {"people": {"scenario": "random_waypoints", "drive": {"mode": "force_limited"}}}
STAGE_ORDER = (  # "  of which": part of the stage above
    "people's poses for the substeps",
    "physics substeps (VSA torque, pybullet, contacts)",
    "  of which the people posed in pybullet",
    "camera frames (render, noise, O_DM, memory)",
    "  of which the cameras' renders, noise, masks",
    "C-obstacle near q + distances",
    "baseline controller (C-force, VST, Arimoto)",
    "observation",
)


def make_env(steps: int, timed_stages: bool = False, **make_kwargs):
    """(env reset, its actions drawn beforehand, its stage times (s, summed), reset to zero)."""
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
        timed(base.people, "apply", "  of which the people posed in pybullet")
        timed(base.people, "plan", "people's poses for the substeps")
        if base.perception is not None:
            timed(base.perception, "maybe_capture", "camera frames (render, noise, O_DM, memory)")
            for cam in base.perception.cameras:
                timed(cam, "capture", "  of which the cameras' renders, noise, masks")
            timed(base.perception, "percept", "C-obstacle near q + distances")
        timed(base.base_controller, "command", "baseline controller (C-force, VST, Arimoto)")
        timed(base, "_observation", "observation")
    env.action_space.seed(0)
    env.reset(seed=0)
    actions = [env.action_space.sample() for _ in range(steps)]
    for label in stages:
        stages[label] = 0.0
    return env, actions, stages


def env_rate(steps: int, **make_kwargs) -> float:
    env, actions, _ = make_env(steps, **make_kwargs)
    rate = steps / timed_steps(env, actions)
    env.close()
    return rate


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


def panda_env(steps: int):
    """(PandaReach-v3 reset, its actions) or None without panda-gym."""
    try:
        import panda_gym  # noqa: F401
    except ImportError:
        return None
    env = gym.make("PandaReach-v3")
    env.action_space.seed(0)
    env.reset(seed=0)
    return env, [env.action_space.sample() for _ in range(steps)]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--steps", type=int, default=3000)
    parser.add_argument("--rounds", type=int, default=6)
    args = parser.parse_args()
    if args.steps < 1 or not 1 <= args.rounds <= args.steps:
        parser.error(f"need --steps >= 1 and 1 <= --rounds <= --steps, got {args.steps} and {args.rounds}")
    n = args.steps
    one_camera = {"perception": {"cameras": [{}]}}
    raw = raw_rate(n)
    rows = [("raw pybullet, same arm and substeps (floor)", raw)]
    rows.append(("no perception, no people", env_rate(n, config={"perception": {"enabled": False}})))
    rows.append(("default config (2 cameras, nobody in view)", env_rate(n)))
    rows.append(("1 camera, a person moving (random_waypoints)", env_rate(n, config={**PEOPLE, **one_camera})))
    rows.append(("everything on, TinyRenderer", env_rate(n, config={**PEOPLE, "perception": {"renderer": "tiny_renderer"}})))
    full, full_actions, stages = make_env(n, timed_stages=True, config=PEOPLE)
    # what any perception is added to: the arm's physics with a person posed at every substep
    bound, bound_actions, _ = make_env(n, config={**PEOPLE, "perception": {"enabled": False}})
    # the people as driven bodies, its stages timed too (the same wrappers' cost as `full`)
    driven, driven_actions, _ = make_env(n, timed_stages=True, config=DRIVEN)
    panda = panda_env(n)
    # in turns: a chunk of each per round
    chunk = n // args.rounds
    full_s, bound_s, driven_s, panda_s, ratios, bound_ratios = 0.0, 0.0, 0.0, 0.0, [], []
    for r in range(args.rounds):
        part = slice(r * chunk, n if r == args.rounds - 1 else (r + 1) * chunk)
        t_full = timed_steps(full, full_actions[part])
        t_bound = timed_steps(bound, bound_actions[part])
        driven_s += timed_steps(driven, driven_actions[part])
        full_s, bound_s = full_s + t_full, bound_s + t_bound
        if panda is not None:
            t_panda = timed_steps(panda[0], panda[1][part])
            panda_s += t_panda
            ratios.append(t_panda / t_full)
            bound_ratios.append(t_panda / t_bound)
    full.close()
    bound.close()
    driven.close()
    full_rate, per_step = n / full_s, full_s / n
    rows.append(("no perception, a person moving", n / bound_s))
    rows.append(("everything on: 2 cameras, a person moving", full_rate))
    rows.append(("everything on, the person driven (force_limited)", n / driven_s))
    print(f"{'configuration':<48} {'steps/s':>9} {'x floor':>8}")
    for name, rate in rows:
        print(f"{name:<48} {rate:>9.0f} {raw / rate:>8.2f}")
    if panda is None:
        print(f"{'PandaReach-v3':<48} {'(panda-gym not installed)':>18}")
    else:
        panda[0].close()
        panda_rate = n / panda_s
        print(f"{'PandaReach-v3 (panda-gym)':<48} {panda_rate:>9.0f} {raw / panda_rate:>8.2f}")
        print(
            f"everything on / PandaReach-v3 = {full_rate / panda_rate:.2f} (timed in {args.rounds} turns; "
            f"per-turn ratios {min(ratios):.2f}-{max(ratios):.2f})"
        )
        print(
            f"no perception, a person moving / PandaReach-v3 = {n / bound_s / panda_rate:.2f} (the same turns; "
            f"per-turn {min(bound_ratios):.2f}-{max(bound_ratios):.2f}): what any perception is added to"
        )
    print(f"everything on, the person driven / kinematic = {full_s / driven_s:.2f} (the same turns)")
    print(f"\nper-stage time, everything on ({per_step * 1e3:.3f} ms per step):")
    top = 0.0
    for name in STAGE_ORDER:
        if name not in stages:
            continue
        t = stages[name] / n
        top += 0.0 if name.startswith(" ") else t
        print(f"  {name:<52} {t * 1e3:>7.3f} ms {100 * t / per_step:>5.1f} %")
    rest = per_step - top
    print(f"  {'rest (action, allocation, reward, info)':<52} {rest * 1e3:>7.3f} ms {100 * rest / per_step:>5.1f} %")
    print(f"\nreproduce: python {' '.join(sys.argv)}")


if __name__ == "__main__":
    main()
