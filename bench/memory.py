"""Resident memory of SoftArmHRC-v0 instances in one process.

    python bench/memory.py [--envs 4]

Depth tables are loaded once and shared read-only by every env that uses them, so the
first env pays for the tables and later ones only for their own pybullet world.
"""

from __future__ import annotations

import argparse
import sys

import gymnasium as gym

import softarm_env  # noqa: F401


def rss_mb() -> float:
    with open("/proc/self/status", encoding="ascii") as fh:
        for line in fh:
            if line.startswith("VmRSS"):
                return int(line.split()[1]) / 1024.0
    raise RuntimeError("no VmRSS in /proc/self/status")


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--envs", type=int, default=4)
    args = parser.parse_args()
    base = rss_mb()
    envs, previous = [], base
    print(f"{'envs':>5} {'RSS over start (MB)':>20} {'this env (MB)':>14}")
    for i in range(args.envs):
        env = gym.make("SoftArmHRC-v0")
        env.reset(seed=i)
        envs.append(env)
        now = rss_mb()
        print(f"{i + 1:>5} {now - base:>20.0f} {now - previous:>14.0f}")
        previous = now
    for env in envs:
        env.close()
    print(f"reproduce: python {' '.join(sys.argv)}")


if __name__ == "__main__":
    main()
