"""Record an episode of a policy as a GIF or MP4 (imageio), with the people visible.

    python -m agents.video --policy baseline --scenario reach_and_retreat --out results/baseline.gif
    python -m agents.video --policy models/ppo_residual.zip --scenario random --seed 3 --out results/ppo.gif

Policies as in `agents.suite`. Frames come from render_mode="rgb_array" (config `render:`);
every `--every`-th control step is kept (default 4: 25 frames/s at 100 Hz control). An
existing file is not overwritten unless --overwrite is given. MP4 needs imageio-ffmpeg; an
--out ending in .png writes a strip of 4 frames spread over the episode (for a README).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np

import softarm_env  # noqa: F401
from softarm_env.config import config_to_dict, load_config, merge

from .episodes import run_episode
from .suite import load_policy

STRIP_FRAMES = 4  # frames in a .png strip


def record(
    policy_spec: str,
    out: Path,
    scenario: str = "random",
    seed: int = 0,
    every: int = 4,
    env_config: str | None = None,
    seconds: float = 8.0,
) -> int:
    """Write the episode to `out`; returns the number of frames."""
    import imageio.v2 as imageio

    env_cfg = load_config(env_config)
    policy, cfg = load_policy(policy_spec, env_cfg)
    env = gym.make(
        "SoftArmHRC-v0",
        render_mode="rgb_array",
        config=merge(config_to_dict(cfg), {"people": {"scenario": scenario}, "task": {"time_limit_s": seconds}}),
    )
    frames = []

    def keep(env_: gym.Env, obs, info: dict) -> None:
        if env_.unwrapped.elapsed_steps % every == 0:  # the reset's frame, then every n-th step
            frames.append(env_.render())

    run_episode(policy, env, seed, keep)
    env.close()
    fps = max(1, round(1.0 / (cfg.sim.control_dt_s * every)))
    out.parent.mkdir(parents=True, exist_ok=True)
    if out.suffix.lower() == ".png":  # a strip of STRIP_FRAMES frames across the episode
        pick = np.linspace(0, len(frames) - 1, STRIP_FRAMES).round().astype(int)
        imageio.imwrite(out, np.concatenate([frames[i] for i in pick], axis=1))
        return STRIP_FRAMES
    if out.suffix.lower() == ".gif":
        imageio.mimsave(out, frames, duration=1.0 / fps, loop=0)
    else:
        imageio.mimsave(out, frames, fps=fps)
    return len(frames)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--policy", default="baseline")
    parser.add_argument("--scenario", default="random")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--every", type=int, default=4)
    parser.add_argument("--env-config", default=None)
    parser.add_argument("--out", type=Path, default=Path("results") / "episode.gif")
    parser.add_argument("--overwrite", action="store_true")
    args = parser.parse_args(argv)
    if args.every < 1:
        raise SystemExit(f"--every {args.every}: must be 1 or more (keep every n-th frame)")
    if args.out.suffix.lower() not in (".gif", ".mp4", ".png"):
        raise SystemExit(f"--out {str(args.out)!r}: must end in .gif, .mp4 or .png (a strip of frames)")
    if args.out.is_dir():
        raise SystemExit(f"--out {str(args.out)!r} is a folder; give a .gif, .mp4 or .png file name")
    if args.out.exists() and not args.overwrite:
        raise SystemExit(f"refusing to overwrite {args.out}; pass --overwrite")
    env_config = args.env_config
    if env_config is None and args.policy.endswith(".zip") and Path(args.policy).with_suffix(".yaml").is_file():
        env_config = str(Path(args.policy).with_suffix(".yaml"))
    n = record(args.policy, args.out, args.scenario, args.seed, args.every, env_config)
    print(f"wrote {args.out} ({n} frames)\nreproduce: python -m agents.video {' '.join(sys.argv[1:])}")


if __name__ == "__main__":
    main()
