"""Reproduce the paper's experiments in simulation, in one command: Table I (the VST tests)
next to the paper's, the avoidance runs, the 2-D C-space sweep, Fig. 11 (stuck states in
the 3-D C-space) and Fig. 12 (a hand entering during a point-to-point task).

    python -m agents.paper                        # results/paper/, figures into docs/figures/
    python -m agents.paper --out results/p2 --figures results/p2/figures

Writes `paper.md`, `paper.json` and each experiment's files in --out, and the figures the
README shows in --figures; an existing --out folder or figure is never overwritten unless
--overwrite is given.
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
from tqdm import tqdm

import softarm_env  # noqa: F401
from agents.evaluation.ends import PathRecorder, classify_end
from agents.evaluation.episodes import run_episode
from agents.policies.baselines import BaselinePolicy

from . import cspace2d, evaluate

# Table I of the paper (real arm): method -> (peak force N, impulse over 3 s after impact N s)
PAPER_TABLE_I = {
    "max": (175.67, 20.54),
    "min": (124.08, 12.19),
    "v_vst": (143.17, 20.78),
    "cf_vsta": (146.05, 10.61),
    "cf_vstb": (104.07, 0.99),
}
NAMES = {"max": "MAX", "min": "MIN (68 %)", "v_vst": "V-VST", "cf_vsta": "CF-VSTa", "cf_vstb": "CF-VSTb"}
ROOT = Path(__file__).resolve().parents[2]
FIGURES = ("vst_forces.png", "cspace2d_paths.png", "fig11_stuck_states.png", "fig12_hand_entering.png")
STUCK_SEEDS = tuple(range(24))


def table_one(rows: list[dict]) -> str:
    """Markdown: the paper's Table I (a crash into a fixed obstacle) next to our crash test,
    absolute values and ratios to MAX."""
    ours = {r["method"]: r for r in rows}
    p_max, i_max = PAPER_TABLE_I["max"]
    o_max, oi_max = ours["max"]["crash_peak_n"], ours["max"]["crash_impulse_3s_ns"]
    lines = [
        "| method | peak, paper (N) | peak, ours (N) | peak / MAX, paper | peak / MAX, ours | "
        "impulse, paper (N s) | impulse, ours (N s) | impulse / MAX, paper | impulse / MAX, ours |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for m, (pp, pi) in PAPER_TABLE_I.items():
        op, oi = ours[m]["crash_peak_n"], ours[m]["crash_impulse_3s_ns"]
        lines.append(
            f"| {NAMES[m]} | {pp:.1f} | {op:.1f} | {pp / p_max:.2f} | {op / o_max:.2f} | {pi:.2f} | "
            f"{oi:.2f} | {pi / i_max:.2f} | {oi / oi_max:.2f} |"
        )
    return "\n".join(lines)


def vst_table(rows: list[dict]) -> str:
    """Markdown: every VST test (step response, fast hand, clamp, crash) per method."""
    lines = [
        "| method | step overshoot (rad) | step mean error (rad) | fast hand peak (N) | fast hand impulse (N s) "
        "| clamp peak (N) | clamp impulse (N s) | crash peak (N) | crash impulse (N s) |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {NAMES[r['method']]} | {r['step_overshoot_rad']:.3f} | {r['step_mean_error_rad']:.3f} | "
            + " | ".join(f"{r[f'{e}_peak_n']:.1f} | {r[f'{e}_impulse_3s_ns']:.2f}" for e in evaluate.IMPACTS)
            + " |"
        )
    return "\n".join(lines)


# ---------------------------------------------------------------------------- Fig. 11
STUCK_KINDS = ("target occupied", "target in the grey area", "limit cycle", "local minimum")


def stuck_episode(env: gym.Env, seed: int) -> dict | None:
    """Run the baseline; if it ends stuck short of the target (one of STUCK_KINDS), what
    the stuck state is; None if it reached the target or was still getting closer."""
    base = env.unwrapped
    recorder = PathRecorder()
    row = run_episode(BaselinePolicy(env), env, seed, recorder)
    path = recorder.path_rad
    facts = classify_end(env, path, row["success"], row["end"])
    if facts["kind"] not in STUCK_KINDS:
        return None
    grid = base.perception.grid
    return {
        "seed": seed,
        **facts,
        "q_rad": path[-1].round(3).tolist(),
        "target_rad": base.task.target_rad.round(3).tolist(),
        "distance_to_target_rad": row["final_distance_rad"],
        "cforce_nm": np.round(recorder.last_info["cforce_nm"], 3).tolist(),
        "path_rad": path,
        "occupied_cells": grid.centres(np.flatnonzero(base.perception.cobstacle.full_map())),
        "frame": env.render(),
        "lower_rad": grid.lower_rad,
        "upper_rad": grid.upper_rad,
    }


def fig11(png: Path, seeds=STUCK_SEEDS) -> list[dict]:
    """Stuck states of the baseline past a static hand (random start and target), each
    with the C-obstacle of the env's depth maps in the 3-D C-space and a rendered frame."""
    cfg = {"people": {"scenario": "static_hand"}, "task": {"time_limit_s": 8.0}}
    env = gym.make("SoftArmHRC-v0", config=cfg, render_mode="rgb_array")
    found = [s for s in (stuck_episode(env, seed) for seed in tqdm(seeds, desc="Fig. 11 episodes")) if s]
    env.close()
    examples = {}
    for s in found:
        examples.setdefault(s["kind"], s)
    _plot_fig11(list(examples.values()), png)
    hidden = ("path_rad", "occupied_cells", "frame", "lower_rad", "upper_rad")
    return [{k: v for k, v in s.items() if k not in hidden} for s in found]


def _plot_fig11(examples: list[dict], png: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = max(len(examples), 1)
    fig = plt.figure(figsize=(6 * n, 10))
    rng = np.random.default_rng(0)
    for k, s in enumerate(examples):
        ax = fig.add_subplot(2, n, k + 1, projection="3d")
        cells = s["occupied_cells"]
        show = cells[rng.choice(len(cells), size=min(len(cells), 4000), replace=False)] if len(cells) else cells
        ax.scatter(*show.T, s=5, color="tab:gray", alpha=0.25, depthshade=False, label="C-obstacle (from the depth maps)")
        p = s["path_rad"]
        ax.plot(*p.T, "b-", lw=1.5, label="path")
        ax.scatter(*p[0], c="g", s=40, label="start")
        ax.scatter(*s["target_rad"], c="r", marker="*", s=120, label="target")
        ax.scatter(*p[-1], c="k", marker="x", s=60, label="stuck")
        for axis, lo, hi in zip("xyz", s["lower_rad"], s["upper_rad"]):
            getattr(ax, f"set_{axis}lim")(lo, hi)
        ax.set_xlabel("q1 (rad)")
        ax.set_ylabel("q2 (rad)")
        ax.set_zlabel("q3 (rad)")
        ax.set_title(f"{s['kind']} (seed {s['seed']}): q = {s['q_rad']}")
        ax.legend(fontsize=7, loc="upper left")
        img = fig.add_subplot(2, n, n + k + 1)
        img.imshow(s["frame"])
        img.set_axis_off()
        img.set_title(f"the arm stuck, {s['distance_to_target_rad']:.2f} rad from the target")
    fig.tight_layout()
    fig.savefig(png, dpi=90)
    plt.close(fig)


# ---------------------------------------------------------------------------- Fig. 12
FIG12_TASK = {
    "start_rad": [0.8, 0.5, 0.3],
    "target_rad": [-0.8, 0.5, 0.3],
    "time_limit_s": 10.0,
    "terminate_on_success": False,
}
FIG12_VIEW = {
    "camera_target_m": [0.35, 0.0, 0.45],
    "camera_distance_m": 1.2,
    "camera_yaw_deg": 60.0,
    "camera_pitch_deg": -30.0,
}
# The arm's forearm crosses (0.45, 0, 0.58) m about 0.95 s into the task. A hand comes from the
# front (+x) into that point: slowly from near it (already in the way; it holds 1 s there and
# goes back), or at 2 m/s from 0.45 m away, timed to arrive as the arm passes.
# name -> (speed m/s, start x of the wrist m, start delay s, motion kind)
FIG12_CASES = {
    "quasi-static hand (0.1 m/s)": (0.1, 0.75, 0.0, "reach_and_retreat"),
    "fast hand (2 m/s)": (2.0, 0.9, 0.72, "approach"),
}
FIG12_POINT_M = (0.45, 0.0, 0.58)
FIG12_FRAMES_S = (0.5, 1.0, 3.0, 6.0, 9.0)


def fig12_hand(speed_m_per_s: float, start_x_m: float, delay_s: float, kind: str) -> dict:
    x, y, z = FIG12_POINT_M
    return {
        "parts": ["hand", "forearm"],
        "shoulder_m": [start_x_m + 0.4, y, z + 0.02],
        "wrist_m": [start_x_m, y, z],
        "motion": {
            "kind": kind,
            "moves": "body",
            "end_m": [x + 0.4, y, z + 0.02],
            "speed_m_per_s": speed_m_per_s,
            "start_delay_s": delay_s,
            "hold_s": 1.0,
        },
    }


def hand_entering(case: tuple[float, float, float, str], scenarios_file: Path) -> dict:
    """A point-to-point task across the workspace while a hand enters the arm's path."""
    import yaml

    scenarios_file.write_text(yaml.safe_dump({"fig12": {"people": [fig12_hand(*case)]}}))
    cfg = {"people": {"scenario": "fig12", "scenarios_file": str(scenarios_file)}, "task": FIG12_TASK, "render": FIG12_VIEW}
    env = gym.make("SoftArmHRC-v0", config=cfg, render_mode="rgb_array")
    base = env.unwrapped
    t, tip, distance, stiffness, force, frames, last = [], [], [], [], [], {}, {}
    reached: list[float] = []

    def record(env_: gym.Env, obs, info: dict) -> None:
        if base.elapsed_steps == 0:
            return
        t.append(base.elapsed_steps * base.control_dt_s)
        if not reached and info["is_success"]:
            reached.append(t[-1])
        tip.append(base.robot.kinematics.points(base.robot.q)["tip"])
        distance.append(info["cartesian_distance_m"])
        stiffness.append(info["stiffness_nm_per_rad"] / base.robot.vsa.max_stiffness_nm_per_rad)
        force.append(info["peak_contact_force_n"])
        for s in [s for s in FIG12_FRAMES_S if s not in frames and t[-1] >= s - 1e-9]:
            frames[s] = env_.render()
        last.update(info)

    run_episode(BaselinePolicy(env), env, 0, record)
    env.close()
    return {
        "t_s": np.array(t),
        "tip_m": np.array(tip),
        "distance_m": np.array(distance),
        "stiffness_fraction": np.array(stiffness),
        "force_n": np.array(force),
        "frames": frames,
        "reached_s": reached[0] if reached else None,
        "impact": last["episode_impact"],
        "withdrawals": last["people_withdrawals"],
    }


def fig12(png: Path, work: Path) -> dict[str, dict]:
    runs = {name: hand_entering(case, work / "fig12_scenario.yaml") for name, case in FIG12_CASES.items()}
    _plot_fig12(runs, png)
    return {
        name: {
            "reached_s": r["reached_s"],
            "peak_force_n": r["impact"]["peak_force_n"],
            "impulse_ns": r["impact"]["impulse_ns"],
            "min_distance_estimate_m": float(np.nanmin(r["distance_m"])),
            "lowest_stiffness_fraction": float(r["stiffness_fraction"].min()),
        }
        for name, r in runs.items()
    }


def _plot_fig12(runs: dict[str, dict], png: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n_frames = len(FIG12_FRAMES_S)
    fig = plt.figure(figsize=(3 * n_frames, 2.6 * len(runs) + 3.5))
    grid = fig.add_gridspec(len(runs) + 1, n_frames, height_ratios=[1.4] + [1.0] * len(runs))
    ax_path = fig.add_subplot(grid[0, :2])
    ax_dist = fig.add_subplot(grid[0, 2:4])
    ax_stiff = fig.add_subplot(grid[0, 4:])
    for row, (name, r) in enumerate(runs.items()):
        ax_path.plot(r["tip_m"][:, 0], r["tip_m"][:, 1], label=name)
        ax_dist.plot(r["t_s"], r["distance_m"], label=name)
        ax_stiff.plot(r["t_s"], r["stiffness_fraction"].min(axis=1), label=name)
        for k, s in enumerate(FIG12_FRAMES_S):
            ax = fig.add_subplot(grid[1 + row, k])
            if s in r["frames"]:
                ax.imshow(r["frames"][s])
            ax.set_axis_off()
            ax.set_title(f"{name}, t = {s} s" if k == 0 else f"t = {s} s", fontsize=8)
    ax_path.set_xlabel("tip x (m)")
    ax_path.set_ylabel("tip y (m)")
    ax_path.set_title("the arm's tip path (top view)")
    ax_path.set_aspect("equal")
    ax_dist.set_xlabel("time (s)")
    ax_dist.set_ylabel("distance estimate (m)")
    ax_dist.set_title("arm to the C-obstacle's people (estimate)")
    ax_stiff.set_xlabel("time (s)")
    ax_stiff.set_ylabel("lowest joint stiffness fraction")
    ax_stiff.set_title("CF-VST stiffness")
    for ax in (ax_path, ax_dist, ax_stiff):
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(png, dpi=80)
    plt.close(fig)


# ---------------------------------------------------------------------------- all of it
def main(argv: list[str] | None = None) -> dict:
    parser = argparse.ArgumentParser(
        prog="python -m agents.paper", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--out", type=Path, default=Path("results") / "paper")
    parser.add_argument(
        "--figures",
        type=Path,
        default=ROOT / "docs" / "figures",
        help="where the README's figures go (default: the repository's docs/figures)",
    )
    parser.add_argument("--overwrite", action="store_true")
    args = parser.parse_args(argv)
    for flag, folder in (("--out", args.out), ("--figures", args.figures)):
        if folder.exists() and not folder.is_dir():
            raise SystemExit(f"{flag} {str(folder)!r} is a file, not a folder")
    existing = [str(p) for p in args.figures.glob("*") if p.name in FIGURES]
    if args.out.exists() and any(args.out.iterdir()):
        existing.insert(0, f"{args.out}/")
    if existing and not args.overwrite:
        raise SystemExit(f"refusing to overwrite {', '.join(existing)}; pass --overwrite")
    args.out.mkdir(parents=True, exist_ok=True)
    args.figures.mkdir(parents=True, exist_ok=True)
    vst_rows = evaluate.vst(args.out / "vst", overwrite=True)
    avoidance_rows = evaluate.avoidance(args.out / "avoidance", overwrite=True)
    sweep_rows = cspace2d.main(["--out", str(args.out / "cspace2d"), "--overwrite"])
    stuck = fig11(args.out / "fig11_stuck_states.png")
    entering = fig12(args.out / "fig12_hand_entering.png", args.out)
    for name, src in (
        ("vst_forces.png", args.out / "vst" / "vst_forces.png"),
        ("cspace2d_paths.png", args.out / "cspace2d" / "cspace2d_paths.png"),
        ("fig11_stuck_states.png", args.out / "fig11_stuck_states.png"),
        ("fig12_hand_entering.png", args.out / "fig12_hand_entering.png"),
    ):
        if src.resolve() != (args.figures / name).resolve():
            shutil.copyfile(src, args.figures / name)
    found = cspace2d.claims(sweep_rows)
    md = "\n\n".join(
        [
            "# The paper's experiments, reproduced in simulation",
            "## Table I: crash into a fixed obstacle (peak force, impulse over 3 s after impact)\n\n" + table_one(vst_rows),
            "## Every VST test\n\n" + vst_table(vst_rows),
            "## Avoidance past a static hand (CF-VSTa)\n\n"
            + "\n".join(
                f"- {r['cforce']}: success {r['success']}, {r['time_s']:.2f} s, min distance estimate "
                f"{r['min_distance_estimate_m']:.3f} m, contact {r['person_contact']}"
                for r in avoidance_rows
            ),
            "## 2-D C-space sweep\n\n"
            + cspace2d.summary_table(sweep_rows)
            + "\n\n"
            + "\n".join(f"- {c}: holds in {h} of {n}, ties {t}" for c, (h, t, n) in found.items()),
            "## Fig. 11: stuck states past a static hand\n\n"
            + "\n".join(
                f"- seed {s['seed']}: {s['kind']} at q = {s['q_rad']} rad, {s['distance_to_target_rad']:.2f} rad from "
                f"the target {s['target_rad']}, neighbourhood {s['grey_fraction']:.0%} grey"
                for s in stuck
            )
            + f"\n\n{len(stuck)} of {len(STUCK_SEEDS)} episodes ended stuck.",
            "## Fig. 12: a hand entering during a point-to-point task\n\n"
            + "\n".join(
                f"- {name}: target reached {'at {:.2f} s'.format(r['reached_s']) if r['reached_s'] else 'never'}, "
                f"peak {r['peak_force_n']:.1f} N, impulse "
                f"{r['impulse_ns']:.2f} N s, closest estimate {r['min_distance_estimate_m']:.3f} m, lowest stiffness "
                f"{r['lowest_stiffness_fraction']:.2f}"
                for name, r in entering.items()
            ),
        ]
    )
    (args.out / "paper.md").write_text(md + "\n")
    (args.out / "paper.json").write_text(
        json.dumps({"vst": vst_rows, "avoidance": avoidance_rows, "stuck": stuck, "fig12": entering}, indent=1, default=float)
    )
    print(md)
    print(f"wrote {args.out}/paper.md and {', '.join(str(args.figures / f) for f in FIGURES)}")
    print(f"reproduce: python -m agents.paper {' '.join(sys.argv[1:])}")
    return {"vst": vst_rows, "avoidance": avoidance_rows, "sweep": sweep_rows, "stuck": stuck, "fig12": entering}


if __name__ == "__main__":
    main()
