"""The momentum observer against the simulator's contacts on the held-out suite's episodes
(the baseline policy, controller.external_torque: observer): detection delay from the first
contact, false alarms (steps sensed in contact more than --release-s after any contact), and
the estimate's error against the ideal external torque while in contact.

    python bench/observer.py [--episodes 40 --per-named 2] [--gain 50 --threshold 0.3]
"""

from __future__ import annotations

import argparse
import time

import gymnasium as gym
import numpy as np

import softarm_env  # noqa: F401
from agents.evaluation.episodes import cases, scenario_config
from agents.policies.baselines import BaselinePolicy


def episode(env, seed: int, release_steps: int) -> dict:
    policy, u = BaselinePolicy(env), env.unwrapped
    obs, _ = env.reset(seed=seed)
    first_contact = first_sensed = None
    false_steps, since_contact, errors, steps = 0, 10**9, [], 0
    while True:
        obs, _, term, trunc, info = env.step(policy.predict(obs)[0])
        steps += 1
        touched = info["peak_contact_force_n"] > 0
        r = u.contact_sensing.observer.residual_nm
        sensed = bool(np.any(np.abs(r) > u.config.controller.observer_threshold_nm))
        since_contact = 0 if touched else since_contact + 1
        if touched and first_contact is None:
            first_contact = steps
        if sensed and first_sensed is None and first_contact is not None:
            first_sensed = steps
        if sensed and since_contact > release_steps:
            false_steps += 1
        if touched:
            ideal = u.robot.body.external_torque_nm()
            errors.append(float(np.abs(r - ideal).max()))
        if term or trunc:
            break
    return {
        "contact": first_contact is not None,
        "delay_steps": None if first_contact is None or first_sensed is None else first_sensed - first_contact,
        "missed": first_contact is not None and first_sensed is None,
        "false_steps": false_steps,
        "steps": steps,
        "error_nm": errors,
    }


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--episodes", type=int, default=40)
    parser.add_argument("--per-named", type=int, default=2)
    parser.add_argument("--gain", type=float, default=50.0, help="observer gain, 1/s")
    parser.add_argument("--threshold", type=float, default=0.3, help="N*m")
    parser.add_argument("--release-s", type=float, default=0.1, help="a detection this long after the last contact is false")
    args = parser.parse_args(argv)
    t0 = time.time()
    controller = {"external_torque": "observer", "observer_gain_per_s": args.gain, "observer_threshold_nm": args.threshold}
    env_cfg = softarm_env.load_config(None, {"controller": controller, "observation": {"info_level": "minimal"}})
    dt = env_cfg.sim.control_dt_s
    rows = []
    for case in cases("test", args.episodes, args.per_named):
        env = gym.make("SoftArmHRC-v0", config=scenario_config(env_cfg, case.scenario))
        rows.append(episode(env, case.seed, int(round(args.release_s / dt))))
        env.close()
    contact = [r for r in rows if r["contact"]]
    delays = [r["delay_steps"] * dt * 1e3 for r in contact if r["delay_steps"] is not None]
    free = [r for r in rows if not r["contact"]]
    errors = [e for r in contact for e in r["error_nm"]]
    print(f"observer gain {args.gain:g} 1/s, threshold {args.threshold:g} N*m, {len(rows)} episodes of the test split\n")
    print("| figure | value |")
    print("|---|---|")
    print(f"| episodes with contact | {len(contact)} |")
    print(f"| detected | {len(delays)} of {len(contact)} ({sum(r['missed'] for r in contact)} missed) |")
    if delays:
        print(f"| detection delay after the first contact, ms: median / worst | {np.median(delays):.0f} / {max(delays):.0f} |")
    print(f"| contact-free episodes with a detection | {sum(r['false_steps'] > 0 for r in free)} of {len(free)} |")
    all_steps = sum(r["steps"] for r in rows)
    print(
        f"| false-alarm steps (> {args.release_s:g} s after any contact), all episodes | {sum(r['false_steps'] for r in rows)} of {all_steps} |"
    )
    if errors:
        print(
            f"| |r - ideal| while in contact, N*m: median / 95th percentile | {np.median(errors):.3f} / {np.percentile(errors, 95):.3f} |"
        )
    print(f"\n{time.time() - t0:.0f} s")


if __name__ == "__main__":
    main()
