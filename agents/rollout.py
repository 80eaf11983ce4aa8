"""Roll out a baseline policy on SoftArmHRC-v0 and print per-episode metrics.

    python -m agents.rollout [--config configs/default.yaml] [--episodes 5] [--seed 0]
                             [--scenario NAME] [--cforce VARIANT] [--stiffness PRESET]

The policy is the env's configured baseline (--cforce/--stiffness reconfigure it); in the
default residual mode its action is zero.
"""

from __future__ import annotations

import argparse
from dataclasses import dataclass

import gymnasium as gym
import numpy as np
from tqdm import tqdm

import softarm_env  # noqa: F401  (registers the ids)
from softarm_env.config import merge
from softarm_env.names import CFORCE_VARIANTS, STIFFNESS_PRESETS

from .baselines import BaselinePolicy, baseline_overrides


@dataclass
class EpisodeMetrics:
    seed: int
    steps: int
    success: bool
    time_s: float
    final_distance_rad: float
    episode_return: float
    impulse_ns: float
    peak_force_n: float


def run_episode(env: gym.Env, policy, seed: int) -> EpisodeMetrics:
    obs, info = env.reset(seed=seed)
    ret, impulse, peak, steps = 0.0, 0.0, 0.0, 0
    while True:
        action, _ = policy.predict(obs, deterministic=True)
        obs, reward, terminated, truncated, info = env.step(action)
        ret += reward
        impulse += info["impulse_ns"]
        peak = max(peak, info["peak_contact_force_n"])
        steps += 1
        if terminated or truncated:
            break
    return EpisodeMetrics(
        seed, steps, bool(info["is_success"]), steps * env.unwrapped.dt, info["distance_to_target_rad"], ret, impulse, peak
    )


def main(argv: list[str] | None = None) -> list[EpisodeMetrics]:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--config", default=None, help="YAML config (default: built-in defaults)")
    parser.add_argument("--episodes", type=int, default=5)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--scenario", default=None, help="people scenario (default: the config's)")
    parser.add_argument("--cforce", choices=CFORCE_VARIANTS, default=None)
    parser.add_argument("--stiffness", choices=STIFFNESS_PRESETS, default=None)
    args = parser.parse_args(argv)
    if args.episodes < 1:
        raise SystemExit(f"--episodes {args.episodes}: must be 1 or more")
    overrides = merge(
        baseline_overrides(args.cforce, args.stiffness), {"people": {"scenario": args.scenario}} if args.scenario else {}
    )
    env = gym.make("SoftArmHRC-v0", config=args.config, overrides=overrides)
    policy = BaselinePolicy(env)
    results = [run_episode(env, policy, args.seed + i) for i in tqdm(range(args.episodes), desc="episodes")]
    env.close()
    print(
        f"{'seed':>5} {'steps':>6} {'success':>8} {'time_s':>7} {'final_err_rad':>13} "
        f"{'return':>8} {'impulse_Ns':>10} {'peak_N':>7}   (policy {policy.name})"
    )
    for m in results:
        print(
            f"{m.seed:>5} {m.steps:>6} {str(m.success):>8} {m.time_s:>7.2f} {m.final_distance_rad:>13.4f} "
            f"{m.episode_return:>8.3f} {m.impulse_ns:>10.4f} {m.peak_force_n:>7.1f}"
        )
    print(
        f"success rate {np.mean([m.success for m in results]):.2f}, mean time "
        f"{np.mean([m.time_s for m in results]):.2f} s over {len(results)} episodes"
    )
    return results


if __name__ == "__main__":
    main()
