"""Learning curves of training runs from their eval.csv: one run's (`plot_run`, which
train.py draws at a run's end) and one recipe's seeds, mean and band (`plot_seeds`).

    python -m agents.training curves RUN [RUN ...] --out PNG
    python -m agents.training curves A1+A2 B1+B2 --out PNG   # runs resumed into new folders
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

OLD_EVAL_NAMES = {"success_rate": "success", "mean_impulse_ns": "impulse_ns"}  # eval.csv before the validation split


def control_steps(row: dict) -> int:
    """An eval.csv row's training budget in control steps (older files: their timesteps)."""
    return int(row.get("control_steps") or row["timesteps"])


def plot_run(run_dir: Path, out: Path | None = None) -> Path:
    """learning_curve.png of a run: the validation checks (success rate, mean impulse, time
    to target) against training steps, the baseline as a dashed line."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = [{OLD_EVAL_NAMES.get(k, k): v for k, v in r.items()} for r in csv.DictReader((Path(run_dir) / "eval.csv").open())]
    base = next(r for r in rows if r["best"] == "baseline")
    rows = [r for r in rows if r["best"] != "baseline"]
    steps = [control_steps(r) for r in rows]
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.6))
    time_key = "time_to_target_s" if "time_to_target_s" in base else "mean_time_s"
    for ax, key, label in zip(
        axes,
        ("success", "impulse_ns", time_key),
        ("success rate", "mean impulse (N s)", "time to target (s)" if time_key == "time_to_target_s" else "episode time (s)"),
    ):
        ax.plot(steps, [float(r[key]) for r in rows], "o-", label="residual policy")
        ax.axhline(float(base[key]), ls="--", color="k", label="baseline")
        best = [(control_steps(r), float(r[key])) for r in rows if r["best"] == "yes"]
        if best:
            ax.plot(*best[-1], "r*", ms=12, label="best model")
        ax.set_xlabel("training control steps")
        ax.set_title(label)
    axes[0].legend(fontsize=8)
    fig.suptitle(f"validation checks of {run_dir}")
    fig.tight_layout()
    out = out or Path(run_dir) / "learning_curve.png"
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


Run = Path | list[Path]  # a run folder, or the folders of one run's phases (resumed into new folders), in order


def run_name(run: Run) -> str:
    return str(run) if isinstance(run, (str, Path)) else "+".join(map(str, run))


def run_rows(run: Run) -> tuple[dict | None, dict[int, dict]]:
    """(the baseline's row, control steps -> check row) of a run's eval.csv; of a run in phases,
    their checks together (a later phase's check at the same step wins), the first phase's
    baseline."""
    base_row, by_step = None, {}
    for run_dir in [run] if isinstance(run, (str, Path)) else run:
        path = Path(run_dir) / "eval.csv"
        if not path.is_file():
            raise FileNotFoundError(f"{path}: no eval.csv (has the run made its first check?)")
        rows = list(csv.DictReader(path.open()))
        base_row = base_row or next((r for r in rows if r["best"] == "baseline"), None)
        checks = {control_steps(r): r for r in rows if r["best"] != "baseline"}
        if checks:  # a phase resumed from an earlier checkpoint: the checks it replaces are dropped
            by_step = {step: r for step, r in by_step.items() if step < min(checks)}
        by_step |= checks
    return base_row, by_step


def seed_table(runs: list[Run]) -> tuple[list[int], dict[str, float], dict[str, np.ndarray]]:
    """(steps every run has checked, the baseline's values, metric -> (runs, steps) array)
    of the eval.csv files of runs of one recipe (success and impulse_ns)."""
    if not runs:
        raise ValueError("plot_seeds needs at least one run folder")
    read = [run_rows(run) for run in runs]
    if read[0][0] is None:
        raise ValueError(f"{run_name(runs[0])}: no baseline row in eval.csv (the run's first line of checks)")
    base_row = read[0][0]
    by_step = [b for _, b in read]
    steps = sorted(set.intersection(*(set(b) for b in by_step)))
    keys = ("success", "impulse_ns")
    table = {k: np.array([[float(b[s][k]) for s in steps] for b in by_step]).reshape(len(runs), len(steps)) for k in keys}
    return steps, {k: float(base_row[k]) for k in keys}, table


def parse_run(text: str) -> Run:
    """A run argument: a folder, or its phases' folders joined by "+" (a folder whose own name
    has a "+" is taken whole when it exists)."""
    path = Path(text)
    if "+" not in text or path.exists():
        return path
    parts = text.split("+")
    if not all(parts):
        raise ValueError(f"run {text!r} has an empty phase: write PHASE1+PHASE2")
    return [Path(part) for part in parts]


def plot_seeds(run_dirs: list[Run], out: Path, title: str = "") -> Path:
    """Learning curves of runs of one recipe with different seeds: per validation check, the
    mean over seeds of the success rate and of the mean impulse, a band from the lowest to
    the highest seed, and the baseline's value (the same validation episodes in every run)
    as a dashed line. Checks are matched by their step count; a step that not every run has
    reached is left out. A run in phases (a list of folders) is one curve."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    steps, base, table = seed_table(run_dirs)
    n = len(run_dirs)
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.6))
    for ax, key, label in zip(axes, ("success", "impulse_ns"), ("success rate", "mean impulse (N s)")):
        values = table[key]
        ax.axhline(base[key], ls="--", color="k", label="baseline")
        if steps:
            ax.fill_between(steps, values.min(0), values.max(0), alpha=0.25, label=f"lowest-highest of {n} seeds")
            ax.plot(steps, values.mean(0), "o-", label=f"mean of {n} seeds")
        ax.set_xlabel("training control steps")
        ax.set_title(f"validation {label}")
    axes[0].legend(fontsize=8)
    fig.suptitle(title or f"validation checks of {', '.join(map(run_name, run_dirs))}", fontsize=9)
    fig.tight_layout()
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


def main(argv: list[str] | None = None) -> Path:
    """`python -m agents.training curves RUN [RUN ...] --out PNG`: plot_seeds of the runs."""
    import argparse

    parser = argparse.ArgumentParser(
        prog="python -m agents.training", description="learning curves of one recipe's seeds (mean and band)"
    )
    parser.add_argument("command", choices=("curves",))
    parser.add_argument(
        "runs", nargs="+", type=parse_run, help='run folders (each with eval.csv); a run in phases as "PHASE1+PHASE2+..."'
    )
    parser.add_argument("--out", type=Path, required=True, help="the PNG to write")
    parser.add_argument("--title", default="")
    parser.add_argument("--overwrite", action="store_true")
    args = parser.parse_args(argv)
    if args.out.exists() and not args.overwrite:
        raise SystemExit(f"refusing to overwrite {args.out}; pass --overwrite")
    try:
        out = plot_seeds(args.runs, args.out, args.title)
    except (FileNotFoundError, ValueError) as exc:
        raise SystemExit(str(exc)) from None
    print(f"wrote {out}")
    return out


if __name__ == "__main__":
    main()
