"""Baseline evaluation: the paper's experiments in simulation, as tables and PNG plots.

    python -m agents.evaluate vst        [--out results/vst]   # Table I: stiffness laws
    python -m agents.evaluate avoidance  [--out results/avoidance]  # C-force variants
    python -m agents.evaluate scenarios  [--out results/scenarios]  # the baseline among people

`vst`: for MAX, MIN, V-VST, CF-VSTa, CF-VSTb (with the MD C-force): a free step response
(overshoot, mean error: performance), a fast hand hitting the held arm, the arm clamping a
hand on a table, and the arm crashing into a hand held across its path with the C-force
kept out of the torque (peak force, impulse over the 3 s after the first impact).
`avoidance`: the point-to-point task past a static hand for each C-force variant.
`scenarios`: the default baseline on the named people scenarios, random start and target
(seeds 0..N-1, 8 s limit): success rate, time to target, impulse, stuck (timed out far
from the target).
Existing output files are never overwritten unless --overwrite is given.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
from tqdm import tqdm

import softarm_env  # noqa: F401
from agents.evaluation.episodes import run_episode, run_episodes
from agents.policies.baselines import BaselinePolicy, baseline_overrides
from softarm_env.config import merge

STIFFNESS_METHODS = ("max", "min", "v_vst", "cf_vsta", "cf_vstb")
CFORCE_VARIANTS = ("none", "static", "md", "pd", "cog")
HOLD = [0.0, 0.3, 0.0]
SWEEP = ([-0.8, 0.5, 0.3], [0.8, 0.5, 0.3])
# (scenario, start, target, seconds, hold the target after reaching it, C-force in torque)
EXPERIMENTS = {
    "step_response": ("empty", [0.0, 0.0, 0.0], [0.6, 0.8, 0.6], 4.0, True, True),
    "fast_hand": ("hand_approach_fast", HOLD, HOLD, 4.0, True, True),
    "clamp": ("hand_clamp", [0.0, 0.6, 0.0], [0.0, -0.2, 0.0], 4.0, True, True),
    "crash": ("hand_block", *SWEEP, 4.0, True, False),
    "static_hand": ("static_hand", *SWEEP, 8.0, False, True),
}
IMPACTS = ("fast_hand", "clamp", "crash")


def make_env(experiment: str, cforce: str, stiffness: str) -> gym.Env:
    """The experiment's env with its baseline set to (cforce, stiffness preset)."""
    scenario, start, target, seconds, hold, cforce_in_torque = EXPERIMENTS[experiment]
    # the paper's impacts: the obstacle presses on, so people do not withdraw here
    cfg = {
        "people": {"scenario": scenario, "withdrawal": {"enabled": False}},
        "task": {"start_rad": start, "target_rad": target, "time_limit_s": seconds, "terminate_on_success": not hold},
        "controller": {"action_mode": "residual", "cforce_in_torque": cforce_in_torque},
    }
    return gym.make("SoftArmHRC-v0", config=merge(cfg, baseline_overrides(cforce, stiffness)))


def run(experiment: str, cforce: str, stiffness: str, seed: int = 0) -> dict:
    """One episode of the baseline (the zero residual); time series and impact summary."""
    env = make_env(experiment, cforce, stiffness)
    t, force, error, stiff, distance = [], [], [], [], []
    last: dict = {}

    def record(env_: gym.Env, obs, info: dict) -> None:
        base = env_.unwrapped
        if base.elapsed_steps == 0:
            return
        t.append(base.elapsed_steps * base.control_dt_s)
        force.append(info["peak_contact_force_n"])
        error.append(info["distance_to_target_rad"])
        stiff.append(obs[base.obs_slices["stiffness_fraction"]].astype(float))
        distance.append(info["cartesian_distance_m"])
        last.update(info)

    row = run_episode(BaselinePolicy(env), env, seed, record)
    env.close()
    return {
        "t_s": np.array(t),
        "force_n": np.array(force),
        "error_rad": np.array(error),
        "stiffness_fraction": np.array(stiff),
        "distance_m": np.array(distance),
        "success": row["success"],
        "impact": last["episode_impact"],
    }


def overshoot_rad(error: np.ndarray) -> float:
    """Largest rebound of the joint-space error after its first minimum (rad)."""
    first_min = int(np.argmax(np.diff(error) > 0)) if np.any(np.diff(error) > 0) else len(error) - 1
    return float(max(0.0, error[first_min:].max() - error[first_min])) if first_min < len(error) - 1 else 0.0


def _guard(paths: list[Path], overwrite: bool) -> None:
    existing = [p for p in paths if p.exists()]
    if existing and not overwrite:
        raise SystemExit(f"refusing to overwrite {', '.join(map(str, existing))}; pass --overwrite")


def vst(out: Path, overwrite: bool) -> list[dict]:
    png, table = out / "vst_forces.png", out / "vst_table.json"
    _guard([png, table], overwrite)
    rows, series = [], {}
    jobs = [(e, s) for e in ("step_response", *IMPACTS) for s in STIFFNESS_METHODS]
    for experiment, method in tqdm(jobs, desc="vst episodes"):
        series[(experiment, method)] = run(experiment, "md", method)
    for method in STIFFNESS_METHODS:
        step = series[("step_response", method)]
        row = {
            "method": method,
            "step_overshoot_rad": overshoot_rad(step["error_rad"]),
            "step_mean_error_rad": float(step["error_rad"].mean()),
        }
        for experiment in IMPACTS:
            imp = series[(experiment, method)]["impact"]
            row[f"{experiment}_peak_n"] = imp["peak_force_n"]
            row[f"{experiment}_impulse_3s_ns"] = imp["impulse_after_impact_ns"]
        rows.append(row)
    header = ["method", "step_overshoot_rad", "step_mean_error_rad"] + [
        f"{e}_{m}" for e in IMPACTS for m in ("peak_n", "impulse_3s_ns")
    ]
    print(" ".join(f"{h:>22}" for h in header))
    for r in rows:
        print(" ".join(f"{r[h]:>22}" if isinstance(r[h], str) else f"{r[h]:>22.3f}" for h in header))
    out.mkdir(parents=True, exist_ok=True)
    table.write_text(json.dumps(rows, indent=2))
    _plot(series, png)
    print(f"wrote {table} and {png}")
    return rows


def _plot(series: dict, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, len(IMPACTS), figsize=(15, 7), sharex="col")
    for col, experiment in enumerate(IMPACTS):
        for method in STIFFNESS_METHODS:
            s = series[(experiment, method)]
            axes[0, col].plot(s["t_s"], s["force_n"], label=method)
            axes[1, col].plot(s["t_s"], s["stiffness_fraction"].min(axis=1), label=method)
        axes[0, col].set_title(experiment.replace("_", " "))
        axes[0, col].set_ylabel("contact force, peak per step (N)")
        axes[1, col].set_ylabel("lowest joint stiffness fraction")
        axes[1, col].set_xlabel("time (s)")
    axes[0, 0].legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def avoidance(out: Path, overwrite: bool) -> list[dict]:
    table = out / "avoidance_table.json"
    _guard([table], overwrite)
    rows = []
    for variant in tqdm(CFORCE_VARIANTS, desc="avoidance episodes"):
        s = run("static_hand", variant, "cf_vsta")
        rows.append(
            {
                "cforce": variant,
                "success": s["success"],
                "time_s": float(s["t_s"][-1]),
                "min_distance_estimate_m": float(s["distance_m"].min()),
                "person_contact": bool(s["impact"]["peak_force_by_part_n"]),
                "peak_n": s["impact"]["peak_force_n"],
            }
        )
    _write_table(rows, AVOIDANCE_COLUMNS, table)
    return rows


# (row key, header, width, number format): what the avoidance and scenario tables print
AVOIDANCE_COLUMNS = (
    ("cforce", "cforce", 8, ""),
    ("success", "success", 8, ""),
    ("time_s", "time_s", 7, ".2f"),
    ("min_distance_estimate_m", "min_dist_m", 11, ".3f"),
    ("person_contact", "contact", 8, ""),
    ("peak_n", "peak_N", 7, ".1f"),
)
SCENARIO_COLUMNS = (
    ("scenario", "scenario", 20, ""),
    ("success_rate", "success", 8, ".2f"),
    ("mean_time_to_target_s", "time_s", 7, ".2f"),
    ("mean_impulse_ns", "impulse_Ns", 10, ".3f"),
)


def _write_table(rows: list[dict], columns: tuple, table: Path) -> None:
    """Print the rows as an aligned table and write them to `table` as JSON."""
    print(" ".join(f"{header:>{width}}" for _, header, width, _ in columns))
    for r in rows:
        print(" ".join(f"{r[key]:>{width}{fmt}}" if fmt else f"{str(r[key]):>{width}}" for key, _, width, fmt in columns))
    table.parent.mkdir(parents=True, exist_ok=True)
    table.write_text(json.dumps(rows, indent=2))
    print(f"wrote {table}")


SCENARIOS = ("static_hand", "hand_approach_slow", "person_pass_through", "reach_and_retreat", "random_waypoints")


def scenarios(out: Path, overwrite: bool, episodes: int = 10, config: str | None = None) -> list[dict]:
    table = out / "scenarios_table.json"
    _guard([table], overwrite)
    rows = []
    for scenario in tqdm(SCENARIOS, desc="scenarios"):
        env = gym.make(
            "SoftArmHRC-v0", config=config, overrides={"people": {"scenario": scenario}, "task": {"time_limit_s": 8.0}}
        )
        results = run_episodes(BaselinePolicy(env), env, list(range(episodes)))
        env.close()
        ok = [r for r in results if r["success"]]
        rows.append(
            {
                "scenario": scenario,
                "episodes": episodes,
                "success_rate": len(ok) / episodes,
                "mean_time_to_target_s": float(np.mean([r["time_s"] for r in ok])) if ok else float("nan"),
                "mean_impulse_ns": float(np.mean([r["impulse_ns"] for r in results])),
            }
        )
    _write_table(rows, SCENARIO_COLUMNS, table)
    return rows


EXPERIMENT_RUNNERS = {"vst": vst, "avoidance": avoidance, "scenarios": scenarios}


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("experiment", choices=tuple(EXPERIMENT_RUNNERS))
    parser.add_argument("--out", type=Path, default=None, help="output folder (default results/<experiment>)")
    parser.add_argument("--overwrite", action="store_true", help="replace existing result files")
    parser.add_argument("--config", default=None, help="base env config (YAML) for `scenarios`")
    args = parser.parse_args(argv)
    out = args.out or Path("results") / args.experiment
    if args.experiment == "scenarios":
        scenarios(out, args.overwrite, config=args.config)
    else:
        EXPERIMENT_RUNNERS[args.experiment](out, args.overwrite)
    print(f"reproduce: python -m agents.evaluate {' '.join(sys.argv[1:])}")


if __name__ == "__main__":
    main()
