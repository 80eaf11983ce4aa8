"""Demonstrations as Minari datasets (the Farama format for offline RL): the episodes of a
policy spec (the baseline, the hand-written teacher rule the clones learn from, a saved model)
on the suite's episodes, one dataset per policy, loadable with `minari.load_dataset`.

    python -m agents.evaluation.datasets --policy baseline --policy escape:0.5:0:0.05:1.0 \\
        --env-config models/ppo_residual.yaml --episodes 200 [--split validation] [--root datasets]

Dataset ids are `softarm-hrc/<policy>-<split>-v0` (the spec made name-safe); they are written
under --root (Minari's MINARI_DATASETS_PATH) and an existing one is refused. Episodes come
from the one episode runner (`run_episode`), so each is the rollout the suite would run, and
its seed and scenario are the dataset episode's `seed` and `options`. Needs the optional
extra: pip install -e ".[datasets]" (minari with HDF5 storage).
"""

from __future__ import annotations

import argparse
import os
import re
from pathlib import Path

import gymnasium as gym
import numpy as np

from agents.policies.loading import load_policy
from softarm_env.config import EnvConfig, load_config

from .episodes import Case, cases, run_episode, scenario_config

NAMESPACE = "softarm-hrc"


def dataset_id(spec: str, split: str) -> str:
    """The Minari id of a policy spec's dataset on a split."""
    name = re.sub(r"[^A-Za-z0-9]+", "_", Path(spec).stem if spec.endswith(".zip") else spec).strip("_").lower()
    return f"{NAMESPACE}/{name}-{split}-v0"


class Recorder(gym.Wrapper):
    """Keeps an episode's observations (T + 1), actions, rewards, terminations and truncations."""

    def reset(self, **kwargs):
        obs, info = self.env.reset(**kwargs)
        self.steps = {"observations": [np.asarray(obs, np.float32)], "actions": [], "rewards": [], "terminations": []}
        self.steps["truncations"] = []
        return obs, info

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        for key, value in zip(
            ("observations", "actions", "rewards", "terminations", "truncations"),
            (np.asarray(obs, np.float32), np.asarray(action, np.float32), float(reward), bool(terminated), bool(truncated)),
        ):
            self.steps[key].append(value)
        return obs, reward, terminated, truncated, info


def record(policy, env_cfg: EnvConfig, suite_cases: list[Case], episode_s: float = 8.0) -> list:
    """One Minari EpisodeBuffer per case: `policy`'s deterministic episode, run by the suite's
    episode runner on the case's scenario and seed."""
    from minari.data_collector import EpisodeBuffer

    buffers = []
    for i, case in enumerate(suite_cases):
        env = Recorder(gym.make("SoftArmHRC-v0", config=scenario_config(env_cfg, case.scenario, episode_s)))
        run_episode(policy, env, case.seed)
        env.close()
        buffers.append(EpisodeBuffer(id=i, seed=case.seed, **env.steps))  # the scenarios: the description
    return buffers


def write_dataset(spec: str, env_cfg: EnvConfig, suite_cases: list[Case], split: str, root: Path):
    """The dataset of `spec` on the cases under root; FileExistsError if its id is taken."""
    import minari

    os.environ["MINARI_DATASETS_PATH"] = str(root)
    ds_id = dataset_id(spec, split)
    if ds_id in minari.list_local_datasets():
        raise FileExistsError(f"dataset {ds_id} exists under {root}; remove it or choose another --root")
    policy, cfg = load_policy(spec, env_cfg)
    env = gym.make("SoftArmHRC-v0", config=scenario_config(cfg, "random"))
    dataset = minari.create_dataset_from_buffers(
        dataset_id=ds_id,
        buffer=record(policy, cfg, suite_cases),
        env=env,
        eval_env=env,
        algorithm_name=spec,
        author="softarm-hrc",
        author_email="softarm-hrc@users.noreply.invalid",
        code_permalink="agents/evaluation/datasets.py",
        description=(
            f"{len(suite_cases)} deterministic episodes of {spec!r} on the {split} split of the suite (8 s each); "
            f"episode i is the case (scenario, seed) i of: {[(c.scenario, c.seed) for c in suite_cases]}"
        ),
    )
    env.close()
    return dataset


def main(argv: list[str] | None = None) -> list[str]:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--policy", action="append", required=True, help="a policy spec (as the suite takes)")
    parser.add_argument("--env-config", default=None, help="the env config (a model's .yaml)")
    parser.add_argument("--episodes", type=int, default=200, help="random-distribution episodes")
    parser.add_argument("--per-named", type=int, default=3, help="episodes per named scenario")
    parser.add_argument("--split", choices=("validation", "test"), default="validation")
    parser.add_argument("--root", type=Path, default=Path("datasets"), help="where the datasets go (MINARI_DATASETS_PATH)")
    args = parser.parse_args(argv)
    if args.episodes < 0 or args.per_named < 0 or args.episodes + args.per_named == 0:
        raise SystemExit(f"--episodes {args.episodes} / --per-named {args.per_named}: need some episodes, none negative")
    if args.root.exists() and not args.root.is_dir():
        raise SystemExit(f"--root {args.root} is a file")
    env_cfg = load_config(args.env_config)
    written = []
    for spec in args.policy:
        try:
            ds = write_dataset(spec, env_cfg, cases(args.split, args.episodes, args.per_named), args.split, args.root)
        except FileExistsError as exc:
            raise SystemExit(str(exc)) from None
        print(f"wrote {ds.spec.dataset_id}: {ds.total_episodes} episodes, {ds.total_steps} steps under {args.root}")
        written.append(ds.spec.dataset_id)
    return written


if __name__ == "__main__":
    main()
