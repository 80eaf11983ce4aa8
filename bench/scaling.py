"""How the step time of SoftArmHRC-v0 grows with the scene: people in view (0, 1, 3, 5, each a
hand and forearm moving between random waypoints) x camera resolution (64x48, 160x120; two
cameras, C-obstacle, MD C-force + CF-VST, residual mode), all in one run.

    python bench/scaling.py [--steps 1500] [--rounds 5] [--out docs/figures/step_time_scaling.png]

Every scene's env is made first, then all are timed in turns (--rounds chunks each), so
that load on a shared machine falls on every scene alike.

Prints a Markdown table (ms per step, and relative to the smallest scene) and writes a PNG.
The first run at 160x120 builds and caches its two depth tables (about 17 s each here).
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

import gymnasium as gym
import numpy as np
import yaml
from steptimer import timed_steps  # bench/, beside this script

import softarm_env  # noqa: F401

PEOPLE = (0, 1, 3, 5)
ZERO = np.zeros(6, np.float32)
RESOLUTIONS = ((64, 48), (160, 120))


def crowd(n: int) -> dict:
    """n hands and forearms around the workspace, each moving between random waypoints."""
    people = []
    for i in range(n):
        angle = -1.2 + 2.4 * i / max(n - 1, 1)
        side = np.array([np.cos(angle), np.sin(angle), 0.0])
        wrist = 0.75 * side + np.array([0.0, 0.0, 0.45])
        people.append(
            {
                "parts": ["hand", "forearm"],
                "shoulder_m": (wrist + 0.4 * side).round(3).tolist(),
                "wrist_m": wrist.round(3).tolist(),
                "motion": {
                    "kind": "random_waypoints",
                    "moves": "hand",
                    "speed_m_per_s": 0.4,
                    "n_waypoints": 20,
                    "box_low_m": [0.35, -0.6, 0.3],
                    "box_high_m": [0.8, 0.6, 0.8],
                },
            }
        )
    return {"people": people}


def make_env(n_people: int, width: int, height: int, scenarios: Path):
    """The env of one scene (everything on, zero residual), reset and 50 steps in."""
    cameras = [
        {"width_px": width, "height_px": height},
        {"position_m": [1.2, 1.5, 1.3], "width_px": width, "height_px": height},
    ]
    cfg = {
        "people": {"scenario": f"crowd{n_people}", "scenarios_file": str(scenarios)},
        "perception": {"cameras": cameras},
        "task": {"time_limit_s": 60.0},
    }
    env = gym.make("SoftArmHRC-v0", config=cfg)
    env.reset(seed=0)
    for _ in range(50):
        env.step(ZERO)
    return env


def step_times_ms(keys: list[tuple[int, int, int]], steps: int, rounds: int, scenarios: Path) -> dict:
    """ms per step of each scene (n_people, width, height), all timed in turns: `rounds`
    chunks of steps / rounds steps each, so that a busy spell slows every scene alike."""
    envs = {key: make_env(*key, scenarios) for key in keys}
    total = dict.fromkeys(keys, 0.0)
    chunk = max(steps // rounds, 1)
    for _ in range(rounds):
        for key, env in envs.items():
            total[key] += timed_steps(env, [ZERO] * chunk)
    for env in envs.values():
        env.close()
    return {key: 1000.0 * t / (chunk * rounds) for key, t in total.items()}


def main(argv: list[str] | None = None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--steps", type=int, default=1500)
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--out", type=Path, default=Path("results") / "step_time_scaling.png")
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        scenarios = Path(tmp) / "crowds.yaml"
        scenarios.write_text(yaml.safe_dump({f"crowd{n}": crowd(n) for n in PEOPLE}))
        times = step_times_ms([(n, w, h) for w, h in RESOLUTIONS for n in PEOPLE], args.steps, args.rounds, scenarios)
    base = times[(0, *RESOLUTIONS[0])]
    print(
        "| people in view | "
        + " | ".join(f"{w}x{h} (ms/step)" for w, h in RESOLUTIONS)
        + " | "
        + " | ".join(f"{w}x{h} (x smallest)" for w, h in RESOLUTIONS)
        + " |"
    )
    print("|---" * (1 + 2 * len(RESOLUTIONS)) + "|")
    for n in PEOPLE:
        row = [f"{times[(n, w, h)]:.2f}" for w, h in RESOLUTIONS] + [f"{times[(n, w, h)] / base:.2f}" for w, h in RESOLUTIONS]
        print(f"| {n} | " + " | ".join(row) + " |")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4))
    for w, h in RESOLUTIONS:
        ax.plot(PEOPLE, [times[(n, w, h)] for n in PEOPLE], "o-", label=f"two cameras {w}x{h}")
    ax.set_xlabel("people in view (hand and forearm each, moving)")
    ax.set_ylabel("time per env step (ms)")
    ax.set_title("SoftArmHRC-v0 step time, everything on")
    ax.set_ylim(bottom=0)
    ax.legend()
    fig.tight_layout()
    args.out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}\nreproduce: python bench/scaling.py {' '.join(sys.argv[1:])}")
    return times


if __name__ == "__main__":
    main()
