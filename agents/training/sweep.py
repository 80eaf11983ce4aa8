"""Sweeps of training runs on Ray Tune: seeds x a grid (or an Optuna search) of training-config
values, each trial one run of train.py's code path, evaluated on the held-out suite.

    python -m agents.sweep --config configs/sweep/residual_scale.yaml            # local Ray
    python -m agents.sweep --config configs/sweep/residual_scale.yaml --resume   # after an interruption
    python -m agents.sweep --config configs/sweep/residual_scale.yaml --address auto   # a running cluster

The sweep folder (default runs/sweeps/<name>) holds `sweep.yaml` (the config it ran),
`trials/<trial>/` (a train.py run folder, plus `suite/` and `result.json` once evaluated),
Tune's own state in `ray/`, and the results: `results.md`, `results.csv` (per configuration:
mean and 95 % confidence interval over seeds of the suite's metrics) and `results.png`
(impulse against time to target). An existing sweep folder is never overwritten; `--resume`
continues it: a grid skips every trial that has its `result.json` (an interrupted trial
continues from its latest checkpoint); a search continues from Tune's saved state.

Needs the optional extra: pip install -e ".[sweep]" (ray[tune], optuna).
"""

from __future__ import annotations

import argparse
import csv
import itertools
import json
import math
import os
import re
import sys
import time
from pathlib import Path
from typing import Any, Literal

import numpy as np
import yaml
from pydantic import Field, model_validator

from agents.evaluation.suite import METRICS, evaluate, suite, summarise
from agents.policies.loading import load_model
from softarm_env.config import ConfigError, Settings, merge, read_yaml, validate
from softarm_env.files import open_atomically, write_text_atomically

from .config import TrainConfig, read_train_yaml
from .run import prepare_run_dir, train

ROOT = Path(__file__).resolve().parents[2]
# two-sided 95 % Student-t quantiles for 1..30 degrees of freedom (then the normal 1.96)
T95 = (
    12.706,
    4.303,
    3.182,
    2.776,
    2.571,
    2.447,
    2.365,
    2.306,
    2.262,
    2.228,
    2.201,
    2.179,
    2.160,
    2.145,
    2.131,
    2.120,
    2.110,
    2.101,
    2.093,
    2.086,
    2.080,
    2.074,
    2.069,
    2.064,
    2.060,
    2.056,
    2.052,
    2.048,
    2.045,
    2.042,
)


class SearchConfig(Settings):
    """An Optuna search instead of a grid: `space` maps dotted training-config keys to
    {"uniform": [lo, hi]}, {"loguniform": [lo, hi]} or {"choice": [values]}; each sampled
    configuration trains once per seed (in one trial) and reports the seeds' mean."""

    num_samples: int = Field(8, ge=1, le=10000)
    metric: Literal[METRICS] = "impulse_ns"
    mode: Literal["min", "max"] = "min"
    space: dict[str, dict[str, tuple[Any, ...]]] = {}


class SweepConfig(Settings):
    """A sweep (configs/sweep/*.yaml). Keys of `grid`, `overrides` and `search.space` are
    dotted paths into the training config (`ppo.learning_rate`, `env.controller.residual_scale`)."""

    name: str = Field(min_length=1, pattern=r"^[A-Za-z0-9_.-]+$")
    train_config: str = "configs/train/default.yaml"
    overrides: dict[str, Any] = {}  # every trial
    grid: dict[str, tuple[Any, ...]] = {}  # the cartesian product of these values
    seeds: tuple[int, ...] = Field((0, 1, 2), min_length=1)
    search: SearchConfig | None = None
    cpus_per_trial: float = Field(1.0, gt=0.0, le=1024.0)
    max_concurrent_trials: int = Field(0, ge=0)  # 0: as many as the cluster's CPUs allow
    suite_episodes: int = Field(20, ge=0)  # held-out suite: random-distribution episodes
    suite_per_named: int = Field(1, ge=0)  # and episodes per named scenario

    @model_validator(mode="after")
    def _some_episodes(self) -> SweepConfig:
        if self.suite_episodes + self.suite_per_named == 0:
            raise ValueError("suite_episodes and suite_per_named are both 0: the suite would have no episodes")
        return self


def dotted(key: str, value: Any) -> dict:
    """{"a.b.c": v} as nested {"a": {"b": {"c": v}}}."""
    out: Any = value
    for part in reversed(key.split(".")):
        out = {part: out}
    return out


def trial_train_data(base: dict, overrides: dict[str, Any], point: dict[str, Any], seed: int) -> dict:
    """The training-config data of one trial."""
    data = dict(base)
    for key, value in {**overrides, **point}.items():
        data = merge(data, dotted(key, value))
    return merge(data, {"seed": seed, "progress_bar": False})


def configuration_name(point: dict[str, Any]) -> str:
    """A folder-safe name of a grid or search point ("default" for none)."""
    name = (
        "_".join(
            f"{k.split('.')[-1]}={v:.4g}" if isinstance(v, float) else f"{k.split('.')[-1]}={v}" for k, v in point.items()
        )
        or "default"
    )
    return re.sub(r"[^A-Za-z0-9._=+-]", "-", name)


def trial_name(point: dict[str, Any], seed: int) -> str:
    return f"{configuration_name(point)}_seed{seed}"


DISTRIBUTIONS = {"uniform": 2, "loguniform": 2, "choice": None}  # kind -> number of arguments (None: any)


def load_sweep_config(path: str | os.PathLike) -> SweepConfig:
    """The sweep config; every trial's training config is checked (ConfigError naming the key):
    each grid point, or each search distribution at its bounds and choices."""
    where = f"sweep config {os.fspath(path)!r}"
    cfg = validate(SweepConfig, read_yaml(path, "sweep config") or {}, where)
    if cfg.grid and cfg.search:
        raise ConfigError(f"{where}: give a grid or a search, not both")
    base = base_train_data(cfg)
    points = grid_points(cfg) or [{}]
    if cfg.search:
        points = [{key: value} for key, spec in cfg.search.space.items() for value in _extremes(key, spec, where)]
    for point in points:
        validate(
            TrainConfig,
            trial_train_data(base, cfg.overrides, point, cfg.seeds[0]),
            f"{where}, trial {configuration_name(point)}",
        ).env_config_model()
    return cfg


def _extremes(key: str, spec: dict[str, tuple[Any, ...]], where: str) -> tuple[Any, ...]:
    """The values a search distribution can reach at its ends (to check them up front)."""
    if len(spec) != 1 or next(iter(spec)) not in DISTRIBUTIONS:
        raise ConfigError(
            f"{where}: search.space.{key} = {spec} must be one of "
            f"{{uniform: [lo, hi]}}, {{loguniform: [lo, hi]}}, {{choice: [values]}}"
        )
    ((kind, args),) = spec.items()
    if kind == "choice":
        if not args:
            raise ConfigError(f"{where}: search.space.{key}.choice is empty")
        return args
    if (
        len(args) != 2
        or not all(isinstance(a, (int, float)) for a in args)
        or not args[0] < args[1]
        or (kind == "loguniform" and args[0] <= 0)
    ):
        raise ConfigError(
            f"{where}: search.space.{key}.{kind} = {list(args)} must be [low, high] with "
            f"low < high{' and low > 0' if kind == 'loguniform' else ''}"
        )
    return args


def resolve(path: str) -> str:
    """A path of the config, absolute: as given if it exists from here, else from the
    repository (trials run in Ray's trial folders)."""
    p = Path(path).expanduser()
    return str(p.resolve() if p.is_absolute() or p.exists() else ROOT / p)


def base_train_data(cfg: SweepConfig) -> dict:
    """The training config data every trial starts from, its paths made absolute."""
    base = read_train_yaml(resolve(cfg.train_config))
    if base.get("env_config"):
        base["env_config"] = resolve(base["env_config"])
    for key in ("scenarios_file", "cache_dir"):
        section = "people" if key == "scenarios_file" else "perception"
        value = base.get("env", {}).get(section, {}).get(key)
        if value:
            base = merge(base, {"env": {section: {key: resolve(value)}}})
    return base


def grid_points(cfg: SweepConfig) -> list[dict[str, Any]]:
    keys = list(cfg.grid)
    return [dict(zip(keys, values)) for values in itertools.product(*(cfg.grid[k] for k in keys))]


# ---------------------------------------------------------------------------- one trial
def run_one(train_data: dict, run_dir: Path, suite_episodes: int, suite_per_named: int) -> dict:
    """Train (unless run_dir already has its result.json), evaluate the best model on the
    held-out suite, cache and return the suite means (plus wall time)."""
    done = run_dir / "result.json"
    if done.is_file():
        return json.loads(done.read_text())
    t0 = time.time()
    cfg = validate(TrainConfig, train_data, f"trial {run_dir.name}")
    if not (run_dir / "final_model.zip").is_file():  # trained already: only the evaluation was cut off
        resume = _latest_checkpoint(run_dir)
        # interrupted before its first checkpoint: start the trial's run folder anew
        prepare_run_dir(run_dir, overwrite=resume is None, resume=resume is not None)
        train(cfg, run_dir, resume=resume)
    env_cfg = cfg.env_config_model()
    rows = evaluate(load_model(run_dir / "best_model.zip"), env_cfg, suite(suite_episodes, suite_per_named), run_dir.name)
    with open_atomically(run_dir / "suite" / "episodes.csv") as fh:
        w = csv.DictWriter(fh, fieldnames=["suite_scenario", "seed", *METRICS], extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    result = {m: mean for m, (mean, _) in summarise(rows).items()}
    result.update(episodes=len(rows), train_seed=cfg.seed, wall_s=round(time.time() - t0, 1), ray_node_id=_ray_node())
    write_text_atomically(done, json.dumps(result, indent=1))
    return result


def _ray_node() -> str | None:
    """The Ray node this trial ran on (None outside Ray): where a cluster put it."""
    try:
        import ray

        return ray.get_runtime_context().get_node_id() if ray.is_initialized() else None
    except ImportError:
        return None


def _latest_checkpoint(run_dir: Path) -> str | None:
    """The newest checkpoint of an interrupted trial, to continue from."""
    ckpts = sorted((run_dir / "checkpoints").glob("*_steps.zip"), key=lambda p: int(p.stem.split("_")[-2]))
    return str(ckpts[-1]) if ckpts else None


def grid_trial(params: dict) -> None:
    """Tune function trainable: one (configuration, seed)."""
    from ray import tune

    t = params["trial"]
    tune.report(run_one(t["train"], Path(t["run_dir"]), t["suite_episodes"], t["suite_per_named"]))


def search_trial(params: dict) -> None:
    """Tune function trainable: one sampled configuration, every seed in turn; reports the mean."""
    from ray import tune

    s = params["sweep"]
    point = {k.replace("__", "."): v for k, v in params.items() if k != "sweep"}
    results = [
        run_one(
            trial_train_data(s["base"], s["overrides"], point, seed),
            Path(s["trials_dir"]) / trial_name(point, seed),
            s["suite_episodes"],
            s["suite_per_named"],
        )
        for seed in s["seeds"]
    ]
    tune.report({**{m: float(np.nanmean([r[m] for r in results])) for m in METRICS}, "seeds": len(results)})


# ---------------------------------------------------------------------------- the sweep
def run_sweep(
    cfg: SweepConfig, out: Path, resume: bool = False, address: str | None = None, num_cpus: int | None = None
) -> list[dict]:
    """Run (or continue) the sweep in folder `out`; returns one summary row per configuration."""
    import ray
    from ray import tune

    out = out.resolve()
    if out.exists() and not out.is_dir():
        raise FileExistsError(f"sweep folder {out} is a file, not a folder")
    if out.exists() and any(out.iterdir()) and not resume:
        raise FileExistsError(f"sweep folder {out} exists; pass --resume to continue it or choose another --out")
    out.mkdir(parents=True, exist_ok=True)
    saved = out / "sweep.yaml"
    if resume and saved.is_file() and yaml.safe_load(saved.read_text()) != cfg.model_dump(mode="json"):
        raise ConfigError(f"--resume: {saved} differs from the sweep config given; resume with the same config")
    write_text_atomically(saved, yaml.safe_dump(cfg.model_dump(mode="json"), sort_keys=False))
    base = base_train_data(cfg)
    trials_dir = out / "trials"
    started_here = not ray.is_initialized()
    if started_here:
        ray.init(
            address=address,
            num_cpus=None if address else (num_cpus or os.cpu_count()),
            include_dashboard=False,
            log_to_driver=False,
        )
    try:
        if cfg.search is None:
            trials = [
                {
                    "run_dir": str(trials_dir / trial_name(point, seed)),
                    "train": trial_train_data(base, cfg.overrides, point, seed),
                    "suite_episodes": cfg.suite_episodes,
                    "suite_per_named": cfg.suite_per_named,
                    "point": point,
                    "seed": seed,
                }
                for point in grid_points(cfg) or [{}]
                for seed in cfg.seeds
            ]
            space, trainable, tune_cfg = {"trial": tune.grid_search(trials)}, grid_trial, {}
        else:
            space = {k.replace(".", "__"): _distribution(tune, k, d) for k, d in cfg.search.space.items()}
            space["sweep"] = {
                "base": base,
                "overrides": cfg.overrides,
                "seeds": list(cfg.seeds),
                "trials_dir": str(trials_dir),
                "suite_episodes": cfg.suite_episodes,
                "suite_per_named": cfg.suite_per_named,
            }
            from ray.tune.search.optuna import OptunaSearch

            tune_cfg = {
                "search_alg": OptunaSearch(seed=0),
                "num_samples": cfg.search.num_samples,
                "metric": cfg.search.metric,
                "mode": cfg.search.mode,
            }
            trainable = search_trial
        resources = tune.with_resources(trainable, {"cpu": cfg.cpus_per_trial})
        if resume and cfg.search is not None and tune.Tuner.can_restore(str(out / "ray")):
            # a search continues from Tune's own state (the searcher's history included)
            tuner = tune.Tuner.restore(str(out / "ray"), trainable=resources, resume_errored=True)
        else:
            tuner = tune.Tuner(
                resources,
                param_space=space,
                tune_config=tune.TuneConfig(max_concurrent_trials=cfg.max_concurrent_trials or None, **tune_cfg),
                run_config=tune.RunConfig(
                    name="ray", storage_path=str(out), verbose=1, failure_config=tune.FailureConfig(max_failures=1)
                ),
            )
        grid = tuner.fit()
    finally:
        if started_here:
            ray.shutdown()
    errors = [r.error for r in grid if r.error]
    if errors:
        raise RuntimeError(f"{len(errors)} trial(s) failed; the first: {errors[0]}")
    rows = summarise_sweep(cfg, trials_dir)
    write_results(rows, cfg, out)
    return rows


def _distribution(tune, key: str, spec: dict[str, tuple[Any, ...]]):
    ((kind, args),) = spec.items()
    makers = {"uniform": tune.uniform, "loguniform": tune.loguniform, "choice": lambda *v: tune.choice(list(v))}
    if kind not in makers:
        raise ConfigError(f"search.space.{key}: {kind!r} is not one of {sorted(makers)}")
    return makers[kind](*args)


def summarise_sweep(cfg: SweepConfig, trials_dir: Path) -> list[dict]:
    """Per configuration (trials that share everything but the seed): mean and 95 % CI
    (Student t) over seeds of each suite metric, from the trials' result.json."""
    groups: dict[str, list[dict]] = {}
    for done in sorted(trials_dir.glob("*/result.json")):
        config = done.parent.name.rsplit("_seed", 1)[0]
        groups.setdefault(config, []).append(json.loads(done.read_text()))
    rows = []
    for config, results in groups.items():
        row: dict[str, Any] = {
            "configuration": config,
            "seeds": len(results),
            "wall_s_per_trial": float(np.mean([r["wall_s"] for r in results])),
        }
        for m in METRICS:
            x = np.array([r.get(m, math.nan) for r in results], dtype=float)  # older trials lack newer metrics
            x = x[np.isfinite(x)]
            t = T95[len(x) - 2] if 2 <= len(x) <= 31 else 1.96
            row[m] = (
                float(x.mean()) if len(x) else math.nan,
                float(t * x.std(ddof=1) / np.sqrt(len(x))) if len(x) > 1 else math.nan,
            )
        rows.append(row)
    return rows


def write_results(rows: list[dict], cfg: SweepConfig, out: Path) -> None:
    header = ["configuration", "seeds"] + list(METRICS) + ["minutes per trial"]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    with open_atomically(out / "results.csv") as fh:
        w = csv.writer(fh)
        w.writerow(["configuration", "seeds"] + [f"{m}_{k}" for m in METRICS for k in ("mean", "ci95")] + ["wall_s_per_trial"])
        for r in rows:
            w.writerow(
                [r["configuration"], r["seeds"]]
                + [f"{v:.6g}" for m in METRICS for v in r[m]]
                + [f"{r['wall_s_per_trial']:.1f}"]
            )
            lines.append(
                f"| {r['configuration']} | {r['seeds']} | "
                + " | ".join(f"{r[m][0]:.3f} ± {r[m][1]:.3f}" for m in METRICS)
                + f" | {r['wall_s_per_trial'] / 60:.1f} |"
            )
    md = "\n".join(lines)
    write_text_atomically(
        out / "results.md",
        f"# Sweep {cfg.name}\n\n{md}\n\nMean and 95 % confidence interval (Student t) "
        "over seeds of each trial's held-out suite means; time to target over "
        "successful episodes.\n",
    )
    print(md)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4.5))
    for r in rows:
        ax.errorbar(
            r["time_to_target_s"][0],
            r["impulse_ns"][0],
            xerr=r["time_to_target_s"][1],
            yerr=r["impulse_ns"][1],
            fmt="o",
            capsize=4,
            label=f"{r['configuration']} (success {r['success'][0]:.2f}, {r['seeds']} seeds)",
        )
    ax.set_xlabel("time to target (s)")
    ax.set_ylabel("impulse per episode (N s)")
    ax.set_title(f"sweep {cfg.name}: mean and 95 % CI over seeds")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "results.png", dpi=110)
    plt.close(fig)


def main(argv: list[str] | None = None) -> list[dict]:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--config", required=True, help="sweep config (configs/sweep/*.yaml)")
    parser.add_argument("--out", type=Path, default=None, help="sweep folder (default runs/sweeps/<name>)")
    parser.add_argument("--resume", action="store_true", help="continue the sweep in --out")
    parser.add_argument("--address", default=None, help="join a running Ray cluster ('auto' or host:port)")
    parser.add_argument("--num-cpus", type=int, default=None, help="local Ray: CPUs to use (default all)")
    args = parser.parse_args(argv)
    if args.num_cpus is not None and (args.num_cpus < 1 or args.address):
        raise SystemExit(f"--num-cpus {args.num_cpus}: must be 1 or more, and only for a local Ray (no --address)")
    try:
        cfg = load_sweep_config(args.config)
    except ConfigError as exc:
        raise SystemExit(str(exc)) from None
    out = args.out or Path("runs") / "sweeps" / cfg.name
    t0 = time.time()
    try:
        rows = run_sweep(cfg, out, args.resume, args.address, args.num_cpus)
    except (FileExistsError, ConfigError) as exc:
        raise SystemExit(str(exc)) from None
    print(
        f"sweep {cfg.name}: {len(rows)} configurations in {(time.time() - t0) / 60:.1f} min; "
        f"wrote {out}/results.md, results.csv, results.png"
    )
    print(f"reproduce: python -m agents.sweep {' '.join(sys.argv[1:])}")
    return rows


if __name__ == "__main__":
    main()
