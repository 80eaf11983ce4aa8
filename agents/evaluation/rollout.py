"""Roll out a baseline policy on SoftArmHRC-v0 and print per-episode metrics.

    python -m agents.rollout [--config configs/default.yaml] [--episodes 5] [--seed 0]
                             [--scenario NAME] [--cforce VARIANT] [--stiffness PRESET]

The policy is the env's configured baseline (--cforce/--stiffness reconfigure it); in the
default residual mode its action is zero.
"""

from __future__ import annotations

import argparse

import gymnasium as gym
import numpy as np

import softarm_env  # noqa: F401  (registers the ids)
from agents.policies.baselines import BaselinePolicy, baseline_overrides
from softarm_env.config import merge
from softarm_env.names import CFORCE_VARIANTS, STIFFNESS_PRESETS

from .episodes import run_episodes


def main(argv: list[str] | None = None) -> list[dict]:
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
    results = run_episodes(policy, env, range(args.seed, args.seed + args.episodes), progress="episodes")
    env.close()
    print(
        f"{'seed':>5} {'steps':>6} {'success':>8} {'time_s':>7} {'final_err_rad':>13} "
        f"{'return':>8} {'impulse_Ns':>10} {'peak_N':>7}   (policy {policy.name})"
    )
    for m in results:
        print(
            f"{m['seed']:>5} {m['steps']:>6} {str(m['success']):>8} {m['time_s']:>7.2f} {m['final_distance_rad']:>13.4f} "
            f"{m['episode_return']:>8.3f} {m['impulse_ns']:>10.4f} {m['peak_force_n']:>7.1f}"
        )
    print(
        f"success rate {np.mean([m['success'] for m in results]):.2f}, mean time "
        f"{np.mean([m['time_s'] for m in results]):.2f} s over {len(results)} episodes"
    )
    return results


if __name__ == "__main__":
    main()
