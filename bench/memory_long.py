"""Resident memory of one SoftArmHRC-v0 over a long run: the random people distribution,
random actions, a reset at every episode's end, RSS after gc.collect() every --every steps.

    python bench/memory_long.py [--steps 1000000] [--every 25000] [--tracemalloc]

With --tracemalloc, what grew in Python's allocations between the first report after
50k steps and each later one, by source line (top 8): where a leak in Python code is.
The target (issue 33): RSS flat within 5 MB after the first 50k steps.
"""

from __future__ import annotations

import argparse
import gc
import time
import tracemalloc

import gymnasium as gym
import numpy as np
from memory import rss_mb  # bench/, beside this script

import softarm_env  # noqa: F401


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--steps", type=int, default=1_000_000)
    parser.add_argument("--every", type=int, default=25_000)
    parser.add_argument("--settle", type=int, default=50_000, help="steps before the flat-within-5-MB check starts")
    parser.add_argument("--tracemalloc", action="store_true")
    args = parser.parse_args(argv)
    if args.tracemalloc:
        tracemalloc.start(8)
    env = gym.make("SoftArmHRC-v0", overrides={"people": {"scenario": "random"}, "observation": {"info_level": "minimal"}})
    rng = np.random.default_rng(0)
    env.reset(seed=0)
    episodes, t0, settled, base_snapshot = 0, time.time(), None, None
    print("| steps | episodes | RSS MB | since settled MB | wall s |")
    print("|---|---|---|---|---|")
    for step in range(1, args.steps + 1):
        _, _, term, trunc, _ = env.step(rng.uniform(-1, 1, env.action_space.shape).astype(np.float32))
        if term or trunc:
            episodes += 1
            env.reset(seed=int(rng.integers(1 << 31)))
        if step % args.every == 0:
            gc.collect()
            rss = rss_mb()
            if step >= args.settle and settled is None:
                settled = rss
                base_snapshot = tracemalloc.take_snapshot() if args.tracemalloc else None
            grown = "" if settled is None else f"{rss - settled:+.1f}"
            print(f"| {step} | {episodes} | {rss:.1f} | {grown} | {time.time() - t0:.0f} |", flush=True)
            if base_snapshot is not None and step > args.settle:
                stats = tracemalloc.take_snapshot().compare_to(base_snapshot, "lineno")
                for s in stats[:8]:
                    print(f"    {s.size_diff / 1e3:+.1f} kB  {s.count_diff:+d} blocks  {s.traceback}", flush=True)
    env.close()


if __name__ == "__main__":
    main()
