"""Evaluate policies on the fixed, seeded held-out suite: a table (Markdown + CSV) and plots.

    python -m agents.suite --policy baseline --policy models/ppo_residual.zip
    python -m agents.suite --policy baseline:pd:cf_vstb --policy random --episodes 20 --out results/suite_x

Policies: `baseline` (the env's configured baseline: the zero residual), `baseline:<cforce>:
<stiffness preset>` (another combination), `zero` (the zero residual, = baseline), `random`,
or an SB3 model file `.zip` (PPO or SAC; its env config is the `.yaml` of the same name
next to it, e.g. models/ppo_residual.yaml, or the run folder's env.yaml, unless
--env-config is given).

The suite: episodes drawn from the training distribution (`people.scenario: random`) with
seeds 2,000,000 + i (training and its held-out checks use other seeds), plus the named
scenarios of the library, each with seeded random start and target; 8 s per episode. Per
policy: success rate, time to target (successful episodes), peak force, impulse, the share
of episodes with a force-limit violation, and cost, as mean and 95 % confidence interval
(normal approximation, 1.96 standard errors) over episodes. Existing output files are never
overwritten unless --overwrite is given.
"""

from __future__ import annotations

import argparse
import csv
import sys
from dataclasses import dataclass
from pathlib import Path

import gymnasium as gym
import numpy as np
from tqdm import tqdm

import softarm_env  # noqa: F401
from softarm_env.config import ConfigError, EnvConfig, config_to_dict, load_config, merge

from .baselines import BaselinePolicy, baseline_overrides
from .training import load_model, run_episodes

NAMED = (
    "static_hand",
    "hand_approach_slow",
    "hand_approach_fast",
    "person_pass_through",
    "reach_and_retreat",
    "random_waypoints",
    "hand_clamp",
)
RANDOM_SEED0, NAMED_SEED0 = 2_000_000, 3_000_000
EPISODE_S = 8.0
METRICS = ("success", "time_to_target_s", "peak_force_n", "impulse_ns", "violation", "cost")


@dataclass(frozen=True)
class Case:
    scenario: str  # "random" or a named scenario
    seed: int


def suite(random_episodes: int = 40, per_named: int = 3) -> list[Case]:
    """The held-out suite's episodes."""
    cases = [Case("random", RANDOM_SEED0 + i) for i in range(random_episodes)]
    cases += [Case(name, NAMED_SEED0 + 100 * k + j) for k, name in enumerate(NAMED) for j in range(per_named)]
    return cases


class RandomPolicy:
    def __init__(self, seed: int = 0) -> None:
        self.rng = np.random.default_rng(seed)

    def predict(self, obs, state=None, episode_start=None, deterministic=True):
        return self.rng.uniform(-1, 1, size=6).astype(np.float32), state


def load_policy(spec: str, env_cfg: EnvConfig):
    """(policy, env config to run it in) for a policy spec (see module docstring)."""
    if spec in ("baseline", "zero"):
        return BaselinePolicy(env_cfg), env_cfg
    if spec.startswith("baseline:"):
        _, cforce, stiffness = spec.split(":")
        cfg = load_config(env_cfg, baseline_overrides(cforce, stiffness))
        return BaselinePolicy(cfg), cfg
    if spec == "random":
        return RandomPolicy(), env_cfg
    path = Path(spec)
    if path.suffix != ".zip" or not path.is_file():
        raise SystemExit(f"--policy {spec!r}: not baseline[:cforce:stiffness], zero, random or an existing .zip")
    try:
        return load_model(path), env_cfg
    except ValueError as exc:
        raise SystemExit(f"--policy {spec!r}: {exc}") from None


def evaluate(policy, env_cfg: EnvConfig, cases: list[Case], name: str = "", episode_s: float = EPISODE_S) -> list[dict]:
    """One row per case: the episode metrics of `policy` (episodes of episode_s)."""
    rows = []
    by_scenario: dict[str, list[Case]] = {}
    for case in cases:
        by_scenario.setdefault(case.scenario, []).append(case)
    with tqdm(total=len(cases), desc=f"suite {name}".strip()) as bar:
        for scenario, group in by_scenario.items():
            cfg = merge(config_to_dict(env_cfg), {"people": {"scenario": scenario}, "task": {"time_limit_s": episode_s}})
            env = gym.make("SoftArmHRC-v0", config=cfg)
            for row in run_episodes(policy, env, [c.seed for c in group]):
                row["suite_scenario"] = scenario if scenario != "random" else f"random:{row['scenario']}"
                row["time_to_target_s"] = row["time_s"] if row["success"] else np.nan
                rows.append(row)
                bar.update(1)
            env.close()
    return rows


def summarise(rows: list[dict]) -> dict[str, tuple[float, float]]:
    """metric -> (mean, 95 % CI half-width) over episodes (time to target: successes only)."""
    out = {}
    for m in METRICS:
        x = np.array([float(r[m]) for r in rows], dtype=float)
        x = x[np.isfinite(x)]
        half = 1.96 * x.std(ddof=1) / np.sqrt(len(x)) if len(x) > 1 else np.nan
        out[m] = (float(x.mean()) if len(x) else np.nan, float(half))
    return out


def write_table(results: dict[str, list[dict]], out: Path) -> str:
    """Markdown and CSV tables of the summaries; returns the Markdown."""
    header = [
        "policy",
        "episodes",
        "success rate",
        "time to target (s)",
        "peak force (N)",
        "impulse (N s)",
        "episodes with a force-limit violation",
        "cost",
    ]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    with (out / "suite.csv").open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["policy", "episodes"] + [f"{m}_{k}" for m in METRICS for k in ("mean", "ci95")])
        for name, rows in results.items():
            s = summarise(rows)
            w.writerow([name, len(rows)] + [f"{v:.6g}" for m in METRICS for v in s[m]])
            cells = [f"{s[m][0]:.3f} ± {s[m][1]:.3f}" for m in METRICS]
            lines.append(f"| {name} | {len(rows)} | " + " | ".join(cells) + " |")
    md = "\n".join(lines)
    (out / "suite.md").write_text(
        md + "\n\n95 % confidence intervals: 1.96 standard errors over episodes; time to target over successful episodes.\n"
    )
    with (out / "episodes.csv").open("w", newline="") as fh:
        keys = [
            "policy",
            "suite_scenario",
            "seed",
            "success",
            "time_s",
            "time_to_target_s",
            "impulse_ns",
            "peak_force_n",
            "violation",
            "cost",
        ]
        w = csv.DictWriter(fh, fieldnames=keys, extrasaction="ignore")
        w.writeheader()
        for name, rows in results.items():
            for r in rows:
                w.writerow({"policy": name, **r})
    return md


def plot(results: dict[str, list[dict]], out: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4.5))
    for name, rows in results.items():
        s = summarise(rows)
        ax.errorbar(
            s["time_to_target_s"][0],
            s["impulse_ns"][0],
            xerr=s["time_to_target_s"][1],
            yerr=s["impulse_ns"][1],
            fmt="o",
            capsize=4,
            label=f"{name} (success {s['success'][0]:.2f})",
        )
    ax.set_xlabel("time to target (s), successful episodes")
    ax.set_ylabel("impulse per episode (N s)")
    ax.set_title("held-out suite: mean and 95 % CI")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "impulse_vs_time.png", dpi=110)
    plt.close(fig)
    scenarios = sorted({r["suite_scenario"] for rows in results.values() for r in rows})
    fig, axes = plt.subplots(2, 1, figsize=(max(8, 0.9 * len(scenarios)), 7), sharex=True)
    width = 0.8 / max(len(results), 1)
    for k, (name, rows) in enumerate(results.items()):
        x = np.arange(len(scenarios)) + k * width
        for ax, metric in zip(axes, ("impulse_ns", "success")):
            vals = [np.mean([float(r[metric]) for r in rows if r["suite_scenario"] == sc] or [np.nan]) for sc in scenarios]
            ax.bar(x, vals, width, label=name)
    axes[0].set_ylabel("mean impulse (N s)")
    axes[1].set_ylabel("success rate")
    axes[1].set_xticks(np.arange(len(scenarios)) + 0.4 - width / 2)
    axes[1].set_xticklabels(scenarios, rotation=35, ha="right", fontsize=8)
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "per_scenario.png", dpi=110)
    plt.close(fig)


def main(argv: list[str] | None = None) -> dict[str, list[dict]]:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--policy", action="append", required=True, help="repeatable; see above")
    parser.add_argument("--env-config", default=None, help="env config YAML (default: the model's .yaml, else the defaults)")
    parser.add_argument("--episodes", type=int, default=40, help="episodes from the random distribution")
    parser.add_argument("--per-named", type=int, default=3, help="episodes per named scenario")
    parser.add_argument("--out", type=Path, default=Path("results") / "suite")
    parser.add_argument("--overwrite", action="store_true")
    args = parser.parse_args(argv)
    for flag, value in (("--episodes", args.episodes), ("--per-named", args.per_named)):
        if value < 0:
            raise SystemExit(f"{flag} {value}: must be 0 or more")
    if args.episodes + args.per_named == 0:
        raise SystemExit("--episodes 0 and --per-named 0: the suite would have no episodes")
    if args.out.exists() and not args.out.is_dir():
        raise SystemExit(f"--out {str(args.out)!r} is a file, not a folder")
    blocker = next((p for p in args.out.parents if p.exists() and not p.is_dir()), None)
    if blocker is not None:
        raise SystemExit(f"--out {str(args.out)!r}: {str(blocker)!r} is a file, so the folder cannot be made there")
    outputs = [args.out / f for f in ("suite.md", "suite.csv", "episodes.csv", "impulse_vs_time.png", "per_scenario.png")]
    existing = [str(p) for p in outputs if p.exists()]
    if existing and not args.overwrite:
        raise SystemExit(f"refusing to overwrite {', '.join(existing)}; pass --overwrite or another --out")
    env_path = args.env_config or next(
        (
            str(c)
            for p in args.policy
            if p.endswith(".zip")
            for c in (Path(p).with_suffix(".yaml"), Path(p).parent / "env.yaml")
            if c.is_file()
        ),
        None,
    )
    try:
        env_cfg = load_config(env_path)
    except ConfigError as exc:
        raise SystemExit(str(exc)) from None
    cases = suite(args.episodes, args.per_named)
    policies = {spec: load_policy(spec, env_cfg) for spec in args.policy}  # every policy checked before any episode
    results = {spec: evaluate(policy, cfg, cases, spec) for spec, (policy, cfg) in policies.items()}
    args.out.mkdir(parents=True, exist_ok=True)
    md = write_table(results, args.out)
    plot(results, args.out)
    print(md)
    print(
        f"env config: {env_path or 'defaults'}; wrote {args.out}/suite.md, suite.csv, episodes.csv, "
        f"impulse_vs_time.png, per_scenario.png"
    )
    print(f"reproduce: python -m agents.suite {' '.join(sys.argv[1:])}")
    return results


if __name__ == "__main__":
    main()
