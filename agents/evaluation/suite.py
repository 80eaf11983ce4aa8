"""Evaluate policies on the fixed, seeded held-out suite: paired tables (Markdown + CSV) and plots.

    python -m agents.suite --policy baseline --policy models/ppo_residual.zip
    python -m agents.suite --policy baseline --policy privileged --episodes 200 --out results/suite_200
    python -m agents.suite --policy baseline:pd:cf_vstb --policy random --episodes 20 --out results/suite_x
    python -m agents.suite --policy baseline --policy escape --episodes 200 --workers 2   # in 2 processes

Policies: `baseline` (the env's configured baseline: the zero residual), `baseline:<cforce>:
<stiffness preset>` (another combination; `baseline:none:max` is no avoidance at all),
`privileged` (the baseline fed the geometric C-obstacle of the people, no camera:
`perception.source: ground_truth`), `zero` (the zero residual, = baseline), `escape[:<after s>
[:<gain>[:<clear m>[:<near rad>[:<near clear m>]]]]]` (a hand-written rule in the C-force-gain
residual's action space: the C-force's gain drops to <gain>, default 0, after <after s>,
default 0.5, without progress, and within <near rad> of the target; with <clear m>, only while
no person the cameras see is within that distance of the arm, <near clear m> for the near
part), `random`, or an SB3 model file `.zip` (PPO or SAC; its env config is the `.yaml` of the
same name next to it, e.g. models/ppo_residual.yaml, or the run folder's env.yaml, unless
--env-config is given). agents.policies.loading `load_policy` loads every spec.

The suite (agents/evaluation/episodes.py `cases`): episodes drawn from the training distribution
(`people.scenario: random`) with seeds 2,000,000 + i, plus the named scenarios of the
library (seeds 3,000,000 + 100 k + j), each with seeded random start and target; 8 s per
episode. `--split validation` runs the validation episodes instead (seeds 1,000,000 + i and
1,500,000 + 100 k + j; training selects models on these), never the same as the test
suite's. Every policy runs the same episodes. Per policy: success rate, time to target
(successful episodes), peak force, impulse, the share of episodes with a force-limit
violation, and cost, as mean and 95 % Student t interval over episodes; then, against the
--baseline (default the first policy), the paired differences (policy - baseline per
episode) of success, impulse, peak force and time to target with 95 % Student t intervals.
Existing output files are never overwritten unless --overwrite is given.

`--from-episodes a/episodes.csv b/episodes.csv` runs no episode: it tables rows recorded
before (the `episodes.csv` of earlier suites, each policy in one file), e.g. a policy's recorded
rows against a baseline re-run under a changed env; --policy picks them by their recorded name.
"""

from __future__ import annotations

import argparse
import csv
import sys
from pathlib import Path

import numpy as np

import softarm_env  # noqa: F401
from agents.policies.cores import set_torch_threads, usable_cores
from agents.policies.loading import load_policy
from softarm_env.config import ConfigError, EnvConfig, load_config
from softarm_env.files import open_atomically, write_text_atomically

from .episodes import (
    EPISODE_S,
    METRICS,
    NAMED,
    SPLIT_SEEDS,
    Case,
    cases,
    evaluate,
    paired_differences,
    paired_table,
    summarise,
    summary_table,
)

__all__ = ["EPISODE_S", "METRICS", "NAMED", "Case", "cases", "evaluate", "suite", "summarise", "main"]
RANDOM_SEED0, NAMED_SEED0 = SPLIT_SEEDS["test"]
OUTPUTS = ("suite.md", "suite.csv", "paired.csv", "episodes.csv", "impulse_vs_time.png", "per_scenario.png")


def suite(
    random_episodes: int = 40, per_named: int = 3, split: str = "test", first_random: int = 0, first_named: int = 0
) -> list[Case]:
    """The held-out suite's episodes (the test split; "validation" for model selection)."""
    return cases(split, random_episodes, per_named, first_random=first_random, first_named=first_named)


def write_table(results: dict[str, list[dict]], out: Path, baseline: str | None = None) -> str:
    """suite.md (the summary table, and the paired table against `baseline` if given),
    suite.csv, paired.csv and episodes.csv in `out`; returns the Markdown."""
    with open_atomically(out / "suite.csv") as fh:
        w = csv.writer(fh)
        w.writerow(["policy", "episodes"] + [f"{m}_{k}" for m in METRICS for k in ("mean", "ci95")])
        for name, rows in results.items():
            s = summarise(rows)
            w.writerow([name, len(rows)] + [f"{v:.6g}" for m in METRICS for v in s[m]])
    md = summary_table(results)
    notes = "95 % intervals: Student t over episodes; time to target over successful episodes."
    if baseline is not None and len(results) > 1:
        md += f"\n\nPaired against {baseline} (policy - baseline, the same episodes):\n\n" + paired_table(results, baseline)
        notes += (
            " Paired: mean [95 % Student t interval] of the per-episode differences; time to target over"
            " the episodes both finished."
        )
        with open_atomically(out / "paired.csv") as fh:
            w = csv.writer(fh)
            w.writerow(["policy", "baseline", "metric", "episodes", "mean", "low95", "high95"])
            for name, rows in results.items():
                if name != baseline:
                    for m, d in paired_differences(rows, results[baseline]).items():
                        w.writerow([name, baseline, m, d.n, f"{d.mean:.6g}", f"{d.low:.6g}", f"{d.high:.6g}"])
    write_text_atomically(out / "suite.md", md + "\n\n" + notes + "\n")
    with open_atomically(out / "episodes.csv") as fh:
        keys = ["policy", "suite_scenario", "seed", "success", "steps", "time_s", "time_to_target_s"]
        keys += ["impulse_ns", "peak_force_n", "contact", "violation", "cost", "end"]
        w = csv.DictWriter(fh, fieldnames=keys, extrasaction="ignore")
        w.writeheader()
        for name, rows in results.items():
            for r in rows:
                w.writerow({"policy": name, **r})
    return md


EPISODE_TYPES = {"seed": int, "steps": int, "success": bool, "contact": bool, "violation": bool}
EPISODE_TEXT = ("policy", "suite_scenario", "end")


def read_episodes(paths: list[Path]) -> dict[str, list[dict]]:
    """policy -> rows, from episodes.csv files `write_table` wrote (a policy in two files is refused)."""
    results: dict[str, list[dict]] = {}
    for path in paths:
        try:
            with open(path, newline="") as fh:
                rows = list(csv.DictReader(fh))
        except OSError as exc:
            raise SystemExit(f"--from-episodes {str(path)!r}: {exc.strerror}") from None
        mine: dict[str, list[dict]] = {}
        for i, raw in enumerate(rows, start=2):
            try:
                row = {k: v if k in EPISODE_TEXT else _parse(k, v) for k, v in raw.items()}
            except (TypeError, ValueError) as exc:
                raise SystemExit(f"--from-episodes {str(path)!r} line {i}: {exc}") from None
            mine.setdefault(row.pop("policy"), []).append(row)
        for name, policy_rows in mine.items():
            if name in results:
                raise SystemExit(f"--from-episodes: policy {name!r} is in more than one file ({str(path)!r})")
            results[name] = policy_rows
    return results


def _parse(key: str, value: str | None):
    if value is None:
        raise ValueError(f"column {key!r} is missing")
    kind = EPISODE_TYPES.get(key, float)
    if kind is bool:
        if value not in ("True", "False"):
            raise ValueError(f"{key} = {value!r} is not True or False")
        return value == "True"
    try:
        return kind(value)
    except ValueError:
        raise ValueError(f"{key} = {value!r} is not a{'n integer' if kind is int else ' number'}") from None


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
    parser.add_argument("--split", choices=tuple(SPLIT_SEEDS), default="test", help="test: the held-out suite (default)")
    parser.add_argument(
        "--first-random", type=int, default=0, help="index of the first random episode (0: the suite's; 400: seed +400)"
    )
    parser.add_argument("--first-named", type=int, default=0, help="index of the first episode of each named scenario")
    parser.add_argument("--baseline", default=None, help="the policy the others are paired against (default: the first)")
    parser.add_argument("--out", type=Path, default=Path("results") / "suite")
    parser.add_argument("--overwrite", action="store_true")
    parser.add_argument("--workers", type=int, default=1, help="processes to run the episodes in (the same rows)")
    parser.add_argument(
        "--from-episodes",
        type=Path,
        nargs="+",
        default=None,
        help="episodes.csv files of earlier suites: table them, run nothing",
    )
    args = parser.parse_args(argv)
    if args.from_episodes:
        return _table_recorded(args)
    if args.workers < 1:
        raise SystemExit(f"--workers {args.workers}: must be 1 or more")
    if args.workers > 1 and "random" in args.policy:
        raise SystemExit(f"--workers {args.workers} with --policy random: its one random stream would be split; use 1 worker")
    for flag, value in (("--episodes", args.episodes), ("--per-named", args.per_named)):
        if value < 0:
            raise SystemExit(f"{flag} {value}: must be 0 or more")
    if args.episodes + args.per_named == 0:
        raise SystemExit("--episodes 0 and --per-named 0: the suite would have no episodes")
    if len(set(args.policy)) != len(args.policy):
        raise SystemExit(f"--policy {args.policy}: a policy is given twice")
    baseline = args.baseline or args.policy[0]
    if baseline not in args.policy:
        raise SystemExit(f"--baseline {baseline!r} is not one of the --policy values {args.policy}")
    check_out(args.out, OUTPUTS, args.overwrite)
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
        suite_cases = suite(args.episodes, args.per_named, args.split, args.first_random, args.first_named)
    except (ConfigError, ValueError) as exc:
        raise SystemExit(str(exc)) from None
    policies = {spec: load_policy(spec, env_cfg) for spec in args.policy}  # every policy checked before any episode
    if args.workers == 1:
        results = {spec: evaluate(policy, cfg, suite_cases, spec) for spec, (policy, cfg) in policies.items()}
    else:
        results = evaluate_in_processes(args.policy, env_cfg, suite_cases, args.workers)
    args.out.mkdir(parents=True, exist_ok=True)
    md = write_table(results, args.out, baseline)
    plot(results, args.out)
    print(md)
    print(
        f"{args.split} split, {len(suite_cases)} episodes per policy; env config: {env_path or 'defaults'}; wrote {args.out}/"
    )
    print(f"reproduce: python -m agents.suite {' '.join(sys.argv[1:] if argv is None else argv)}")
    return results


def _table_recorded(args: argparse.Namespace) -> dict[str, list[dict]]:
    """main for --from-episodes: the recorded rows of the --policy names, tabled and paired."""
    recorded = read_episodes(args.from_episodes)
    missing = [p for p in args.policy if p not in recorded]
    if missing:
        raise SystemExit(f"--policy {missing}: not in the --from-episodes files, which hold {sorted(recorded)}")
    baseline = args.baseline or args.policy[0]
    if baseline not in args.policy:
        raise SystemExit(f"--baseline {baseline!r} is not one of the --policy values {args.policy}")
    check_out(args.out, OUTPUTS, args.overwrite)
    results = {p: recorded[p] for p in args.policy}
    for name, rows in results.items():  # every pair checked before any file is written
        try:
            paired_differences(rows, results[baseline])
        except ValueError as exc:
            raise SystemExit(f"--from-episodes: {name!r} against {baseline!r}: {exc}") from None
    args.out.mkdir(parents=True, exist_ok=True)
    md = write_table(results, args.out, baseline)
    plot(results, args.out)
    print(md)
    print(f"recorded episodes of {len(results)} policies from {[str(p) for p in args.from_episodes]}; wrote {args.out}/")
    return results


CHUNK = 10  # episodes per task when the suite is spread over processes


def _evaluate_chunk(task: tuple) -> tuple[str, int, list[dict]]:
    spec, env_dict, start, chunk, episode_s = task
    policy, cfg = load_policy(spec, load_config(env_dict))
    return spec, start, evaluate(policy, cfg, chunk, spec, episode_s, progress=False)


def evaluate_in_processes(
    specs: list[str], env_cfg: EnvConfig, suite_cases: list[Case], workers: int, episode_s: float = EPISODE_S
) -> dict[str, list[dict]]:
    """`evaluate` of every policy spec on the cases, the episodes spread over `workers`
    processes in chunks; the rows are those one process gives, in case order."""
    import multiprocessing as mp

    from tqdm import tqdm

    from softarm_env.config import config_to_dict

    env_dict = config_to_dict(env_cfg)
    tasks = [(spec, i, suite_cases[i : i + CHUNK]) for spec in specs for i in range(0, len(suite_cases), CHUNK)]
    parts: dict[str, dict[int, list[dict]]] = {spec: {} for spec in specs}
    # a model's torch takes each worker's share of the cores, not one thread per core (agents/policies/cores.py)
    threads = max(1, usable_cores() // workers) if any(spec.endswith(".zip") for spec in specs) else None
    pool = mp.get_context("spawn").Pool(workers, initializer=set_torch_threads, initargs=(threads,))
    with pool, tqdm(total=len(specs) * len(suite_cases), desc="episodes") as bar:
        for spec, start, rows in pool.imap_unordered(_evaluate_chunk, [(s, env_dict, i, c, episode_s) for s, i, c in tasks]):
            parts[spec][start] = rows
            bar.update(len(rows))
    return {spec: [r for start in sorted(parts[spec]) for r in parts[spec][start]] for spec in specs}


def check_out(out: Path, outputs: tuple[str, ...], overwrite: bool) -> None:
    """Exit, before any episode, if `out` is a file or lies below one, or if it holds one
    of `outputs` and overwrite is not given."""
    if out.exists() and not out.is_dir():
        raise SystemExit(f"--out {str(out)!r} is a file, not a folder")
    blocker = next((p for p in out.parents if p.exists() and not p.is_dir()), None)
    if blocker is not None:
        raise SystemExit(f"--out {str(out)!r}: {str(blocker)!r} is a file, so the folder cannot be made there")
    existing = [str(out / f) for f in outputs if (out / f).exists()]
    if existing and not overwrite:
        raise SystemExit(f"refusing to overwrite {', '.join(existing)}; pass --overwrite or another --out")


if __name__ == "__main__":
    main()
