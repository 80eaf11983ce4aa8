"""Table I's crash episodes (the arm sweeping into a held forearm, each stiffness law, the
paper's runs: agents/paper/evaluate.py) with kinematic and with force-limited people
(`people.drive.mode`): peak force and the impulse over 3 s after the first impact.

    python bench/people_drive.py
"""

from __future__ import annotations

import sys
from pathlib import Path

import gymnasium as gym

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import softarm_env  # noqa: E402
from agents.evaluation.episodes import run_episode  # noqa: E402
from agents.paper.evaluate import STIFFNESS_METHODS, make_env  # noqa: E402
from agents.policies.baselines import BaselinePolicy  # noqa: E402

MODES = ("kinematic", "force_limited")


def crash(law: str, mode: str) -> tuple[float, float]:
    """(peak force N, impulse over 3 s N s) of Table I's crash episode for one stiffness law."""
    paper = make_env("crash", "md", law)
    cfg = softarm_env.load_config(paper.unwrapped.config, {"people": {"drive": {"mode": mode}}})
    paper.close()
    env = gym.make("SoftArmHRC-v0", config=cfg)
    try:
        row = run_episode(BaselinePolicy(env), env, 0)
        return row["peak_force_n"], env.unwrapped.impact.episode.impulse_after_impact_ns
    finally:
        env.close()


def main() -> None:
    print(
        "| stiffness law | peak force, kinematic (N) | peak, force-limited (N) | impulse 3 s, kinematic (N s) | impulse, force-limited (N s) |"
    )
    print("|---|---|---|---|---|")
    for law in STIFFNESS_METHODS:
        (pk, ik), (pd, id_) = (crash(law, mode) for mode in MODES)
        print(f"| {law} | {pk:.1f} | {pd:.1f} | {ik:.2f} | {id_:.2f} |", flush=True)


if __name__ == "__main__":
    main()
