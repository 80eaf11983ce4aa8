"""The physics step by convergence: the same episodes at physics steps of 0.25-2.5 ms
(control stays 10 ms, the people posed at every substep), without and with a contact step
(`sim.contact_physics_dt_s`: control steps in or within 3 cm of contact run at that step),
each figure against the run at 0.25 ms everywhere.

    python bench/convergence.py [--suite-episodes 20 --suite-per-named 4] [--contact-steps 0 0.0005 0.00025]
                                [--out docs/figures/convergence.png]
    python bench/convergence.py --parts suite --suite-policy baseline:none:max --suite-episodes 60 \
                                --suite-per-named 4 --contact-steps 0.0005 --steps 0.0005 0.001 0.0025

--suite-policy runs another policy on the suite's episodes (a policy spec, as agents.suite's
--policy): the baseline touches people in a few of them, the arm without avoidance in many.

Tables (Markdown, stdout):
- Table I's crash episodes (a hand held across the arm's sweep, the C-force kept out of the
  torque) for every stiffness law: peak force, impulse over the 3 s after the first impact,
  time of the first contact;
- a policy's (the baseline's by default) contact episodes of the held-out suite (test
  split): the per-episode peak force and impulse, median and worst relative error paired
  against the finest step, and pooled over every episode the mean peak and the total impulse;
- the free motion (Table I's step response, nobody present): the largest joint-angle error
  against the finest step, and the VSA stiffness's largest relative error;
- solver iterations: the crash figures at the chosen step with 2x the default's iterations.
--parts picks among them (default: all); --steps the steps compared with 0.25 ms.
The rule (issue 32): the largest step at which every figure stays within 5 % of the 0.25 ms
figures (the suite: per-episode paired median) and Table I's orderings hold.
"""

from __future__ import annotations

import argparse
import csv
import time
from pathlib import Path

import gymnasium as gym
import numpy as np

import softarm_env  # noqa: F401
from agents.evaluation.episodes import cases, run_episode, scenario_config
from agents.paper.evaluate import STIFFNESS_METHODS, make_env
from agents.policies.baselines import BaselinePolicy
from agents.policies.loading import load_policy
from softarm_env.files import open_atomically

STEPS_S = (0.00025, 0.0005, 0.001, 0.002, 0.0025)
FINEST_S = STEPS_S[0]
TOLERANCE = 0.05
PARTS = ("crash", "free", "suite", "solver")


def sim_overrides(physics_dt_s: float, contact_step_s: float, solver_iterations: int | None = None) -> dict:
    # a contact step no finer than the free step is none (the config refuses a coarser one)
    sim = {"physics_dt_s": physics_dt_s, "contact_physics_dt_s": contact_step_s if contact_step_s < physics_dt_s else 0.0}
    if solver_iterations is not None:
        sim["solver_iterations"] = solver_iterations
    return {"sim": sim}


def crash(stiffness: str, physics_dt_s: float, contact_step_s: float, solver_iterations: int | None = None) -> dict:
    """Table I's crash episode for one stiffness law at one physics step."""
    base = make_env("crash", "md", stiffness)
    cfg = softarm_env.load_config(base.unwrapped.config, sim_overrides(physics_dt_s, contact_step_s, solver_iterations))
    base.close()
    env = gym.make("SoftArmHRC-v0", config=cfg)
    row = run_episode(BaselinePolicy(env), env, 0)
    ep = env.unwrapped.impact.episode
    env.close()
    first = ep.first_impact_time_s
    return {
        "peak_force_n": row["peak_force_n"],
        "impulse_3s_ns": ep.impulse_after_impact_ns,
        "first_contact_s": np.nan if first is None else first,
    }


def free_motion(physics_dt_s: float, contact_step_s: float) -> dict:
    """Table I's step response (nobody present): the joint path (T, 3) rad and the VSA stiffness (T, 3)."""
    base = make_env("step_response", "md", "max")
    cfg = softarm_env.load_config(base.unwrapped.config, sim_overrides(physics_dt_s, contact_step_s))
    base.close()
    env = gym.make("SoftArmHRC-v0", config=cfg)
    path, stiffness = [], []

    def hook(e, obs, info):
        path.append(e.unwrapped.robot.q.copy())
        stiffness.append(e.unwrapped.robot.vsa.stiffness_nm_per_rad.copy())

    run_episode(BaselinePolicy(env), env, 0, hook)
    env.close()
    return {"q_rad": np.array(path), "stiffness_nm_per_rad": np.array(stiffness)}


def suite_contacts(
    physics_dt_s: float, contact_step_s: float, suite_cases, policy_spec: str = "baseline", env_config: str | None = None
) -> list[dict]:
    """A policy's rows (the baseline's by default) on the suite's cases at one physics step, in
    env_config (a YAML path; None: the defaults) with the step under study on top."""
    rows = []
    env_cfg = softarm_env.load_config(
        env_config, {"observation": {"info_level": "minimal"}, **sim_overrides(physics_dt_s, contact_step_s)}
    )
    policy, env_cfg = load_policy(policy_spec, env_cfg)
    by_scenario: dict[str, list] = {}
    for case in suite_cases:
        by_scenario.setdefault(case.scenario, []).append(case)
    for scenario, group in by_scenario.items():
        env = gym.make("SoftArmHRC-v0", config=scenario_config(env_cfg, scenario))
        for case in group:
            row = run_episode(policy, env, case.seed)
            rows.append({"case": (case.scenario, case.seed), **row})
        env.close()
    return rows


ROW_FIELDS = (
    "mode",
    "physics_dt_s",
    "suite_scenario",
    "scenario",
    "seed",
    "success",
    "steps",
    "peak_force_n",
    "impulse_ns",
    "end",
)


def write_rows(path: Path, rows: list[dict]) -> None:
    """The suite's per-episode rows as CSV, written atomically."""
    with open_atomically(path) as f:
        writer = csv.DictWriter(f, ROW_FIELDS, extrasaction="ignore")
        writer.writeheader()
        writer.writerows(rows)


def read_reference_rows(path: Path, suite_cases) -> dict:
    """The 0.25 ms rows (no contact step) of an earlier --rows-out, by case; SystemExit unless
    they cover exactly these cases."""
    rows = {}
    with path.open() as f:
        for r in csv.DictReader(f):
            if float(r["physics_dt_s"]) == FINEST_S:
                case = (r["suite_scenario"], int(r["seed"]))
                rows[case] = {
                    "case": case,
                    "scenario": r["scenario"],
                    "seed": case[1],
                    "success": r["success"] == "True",
                    "peak_force_n": float(r["peak_force_n"]),
                    "impulse_ns": float(r["impulse_ns"]),
                    "steps": int(r["steps"]),
                    "end": r["end"],
                }
    wanted = {(c.scenario, c.seed) for c in suite_cases}
    if set(rows) != wanted:
        raise SystemExit(f"--reference-rows {path}: its 0.25 ms rows cover {len(rows)} cases, not these {len(wanted)}")
    return rows


def rel(x: float, ref: float) -> float:
    return (x - ref) / ref if ref else (0.0 if x == ref else np.inf)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--suite-episodes", type=int, default=20, help="random test-split episodes")
    parser.add_argument("--suite-per-named", type=int, default=4, help="test-split episodes per named scenario")
    parser.add_argument("--contact-steps", type=float, nargs="+", default=[0.0, 0.0005, 0.00025], help="s; 0: none")
    parser.add_argument("--out", type=Path, default=None, help="a PNG of the crash peaks and suite errors against the step")
    parser.add_argument("--parts", nargs="+", choices=PARTS, default=list(PARTS), help="which studies to run")
    parser.add_argument("--steps", type=float, nargs="+", default=list(STEPS_S[1:]), help="s, compared with 0.25 ms")
    parser.add_argument("--suite-policy", default="baseline", help="policy spec run on the suite's episodes")
    parser.add_argument("--env-config", default=None, help="the suite's env config (YAML; a model's own)")
    parser.add_argument("--rows-out", type=Path, default=None, help="a CSV of the suite's episodes at every step")
    parser.add_argument(
        "--reference-rows", type=Path, default=None, help="an earlier --rows-out whose 0.25 ms rows to reuse (same cases)"
    )
    args = parser.parse_args(argv)
    for path in (args.out, args.rows_out):
        if path is not None and path.exists():
            raise SystemExit(f"refusing to overwrite {path}")
    if args.suite_policy == "random":
        raise SystemExit("--suite-policy random: its actions differ between steps, so no pairing; give a rule or a model")
    if args.out is not None and not {"crash", "suite"} <= set(args.parts):
        raise SystemExit("--out plots the crash and suite parts: give --parts with both")
    bad = [dt for dt in args.steps if not 0 < dt <= 0.01]
    if bad:
        raise SystemExit(f"--steps {bad}: physics steps are in s, in (0, 0.01]")
    steps = (FINEST_S, *sorted(set(args.steps) - {FINEST_S}))
    for dt in steps:  # a step the control step does not divide is refused now, not after the reference runs
        for contact in args.contact_steps:
            try:
                softarm_env.load_config(None, sim_overrides(dt, contact))
            except softarm_env.ConfigError as exc:
                raise SystemExit(f"--steps {dt:g} with --contact-steps {contact:g}: {exc}") from None
    t0 = time.time()
    modes = {("no contact step" if c == 0 else f"contact step {c * 1e3:g} ms"): c for c in args.contact_steps}

    if "crash" in args.parts:
        print("## Table I's crash episodes (a hand held across the sweep), against 0.25 ms\n")
        crash_rows = {}
        for mode, contact in modes.items():
            print(f"### {mode}\n")
            print("| law | step ms | peak N | Δ peak | impulse 3 s N·s | Δ impulse | first contact s | Δ first contact ms |")
            print("|---|---|---|---|---|---|---|---|")
            for law in STIFFNESS_METHODS:
                ref = crash(law, FINEST_S, 0.0)
                for dt in steps:
                    r = ref if dt == FINEST_S and not contact else crash(law, dt, contact)
                    crash_rows[(mode, law, dt)] = (r, ref)
                    print(
                        f"| {law} | {dt * 1e3:g} | {r['peak_force_n']:.2f} | {100 * rel(r['peak_force_n'], ref['peak_force_n']):+.1f} % "
                        f"| {r['impulse_3s_ns']:.3f} | {100 * rel(r['impulse_3s_ns'], ref['impulse_3s_ns']):+.2f} % "
                        f"| {r['first_contact_s']:.4f} | {1e3 * (r['first_contact_s'] - ref['first_contact_s']):+.1f} |",
                        flush=True,
                    )
            print()
            for dt in steps:
                peaks = [crash_rows[(mode, law, dt)][0]["peak_force_n"] for law in STIFFNESS_METHODS]
                order = [STIFFNESS_METHODS[i] for i in np.argsort(peaks)[::-1]]
                print(f"- {dt * 1e3:g} ms: peak order {' > '.join(order)}")
            print()

    if "free" in args.parts:
        print("## Free motion (Table I's step response, nobody present), against 0.25 ms\n")
        print("| mode | step ms | largest joint error rad | largest stiffness error |")
        print("|---|---|---|---|")
        ref = free_motion(FINEST_S, 0.0)
        for mode, contact in modes.items():
            for dt in steps:
                r = free_motion(dt, contact)
                n = min(len(r["q_rad"]), len(ref["q_rad"]))
                err = np.abs(r["q_rad"][:n] - ref["q_rad"][:n]).max()
                k_err = (
                    np.abs(r["stiffness_nm_per_rad"][:n] - ref["stiffness_nm_per_rad"][:n]) / ref["stiffness_nm_per_rad"][:n]
                ).max()
                print(f"| {mode} | {dt * 1e3:g} | {err:.4f} | {100 * k_err:.2f} % |", flush=True)
        print()

    if "suite" in args.parts:
        suite_cases = cases("test", args.suite_episodes, args.suite_per_named)
        print(
            f"## {args.suite_policy}'s contact episodes of the held-out suite ({len(suite_cases)} episodes), against 0.25 ms\n"
        )
        print(
            "| mode | step ms | contact episodes | peak: median Δ | peak: worst Δ | impulse: median Δ | impulse: worst Δ "
            "| mean peak Δ | total impulse Δ | success |"
        )
        print("|---|---|---|---|---|---|---|---|---|---|")
        runs: dict[str, dict] = {}  # per distinct sim config: a step pair that means the same runs once

        def suite_rows(dt: float, contact: float) -> dict:
            key = repr(sim_overrides(dt, contact))
            if key not in runs:
                rows = suite_contacts(dt, contact, suite_cases, args.suite_policy, args.env_config)
                runs[key] = {r["case"]: r for r in rows}
            return runs[key]

        if args.reference_rows is not None:  # the 0.25 ms runs of an earlier --rows-out on the same cases
            runs[repr(sim_overrides(FINEST_S, 0.0))] = read_reference_rows(args.reference_rows, suite_cases)
        ref_rows = suite_rows(FINEST_S, 0.0)
        contact_cases = [c for c, r in ref_rows.items() if r["peak_force_n"] > 0]
        if not contact_cases:
            raise SystemExit(f"{args.suite_policy} touched nobody in {len(suite_cases)} episodes: give more episodes")
        suite_errors, table = {}, []
        for mode, contact in modes.items():
            for dt in steps:
                rows = suite_rows(dt, contact)
                table.extend(
                    {"mode": mode, "physics_dt_s": dt, "suite_scenario": row["case"][0], **row} for row in rows.values()
                )
                dp = np.array([rel(rows[c]["peak_force_n"], ref_rows[c]["peak_force_n"]) for c in contact_cases])
                di = np.array([rel(rows[c]["impulse_ns"], ref_rows[c]["impulse_ns"]) for c in contact_cases])
                success = np.mean([rows[c]["success"] for c in rows])
                suite_errors[(mode, dt)] = (np.median(dp), np.median(di))
                worst_p, worst_i = dp[np.argmax(np.abs(dp))], di[np.argmax(np.abs(di))]
                # pooled over every episode: what a suite's mean reads (chaotic episodes cancel)
                total_i = rel(sum(r["impulse_ns"] for r in rows.values()), sum(r["impulse_ns"] for r in ref_rows.values()))
                mean_p = rel(
                    np.mean([rows[c]["peak_force_n"] for c in rows]), np.mean([r["peak_force_n"] for r in ref_rows.values()])
                )
                print(
                    f"| {mode} | {dt * 1e3:g} | {len(contact_cases)} | {100 * np.median(dp):+.1f} % | {100 * worst_p:+.0f} % "
                    f"| {100 * np.median(di):+.1f} % | {100 * worst_i:+.0f} % | {100 * mean_p:+.1f} % | {100 * total_i:+.1f} % "
                    f"| {success:.3f} |",
                    flush=True,
                )
        print()
        if args.rows_out is not None:
            write_rows(args.rows_out, table)
            print(f"wrote {args.rows_out}")

    if "solver" in args.parts:
        default = softarm_env.load_config(None).sim
        print(
            f"## Solver iterations (crash episodes, the default steps: {default.physics_dt_s * 1e3:g} ms, contact {default.contact_physics_dt_s * 1e3:g} ms)\n"
        )
        print("| law | iterations | peak N | impulse 3 s N·s |")
        print("|---|---|---|---|")
        for law in STIFFNESS_METHODS:
            for iterations in (50, 100):
                r = crash(law, default.physics_dt_s, default.contact_physics_dt_s, iterations)
                print(f"| {law} | {iterations} | {r['peak_force_n']:.2f} | {r['impulse_3s_ns']:.3f} |", flush=True)
    print(f"\n{time.time() - t0:.0f} s")

    if args.out is not None:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, axes = plt.subplots(1, 2, figsize=(10, 3.6))
        for mode in modes:
            style = "--" if modes[mode] == 0 else "-"
            for law in STIFFNESS_METHODS:
                y = [
                    100 * rel(*(lambda r, ref: (r["peak_force_n"], ref["peak_force_n"]))(*crash_rows[(mode, law, dt)]))
                    for dt in steps
                ]
                axes[0].plot([dt * 1e3 for dt in steps], y, "o" + style, label=f"{law}, {mode}" if law == "max" else None)
            axes[1].plot(
                [dt * 1e3 for dt in steps], [100 * suite_errors[(mode, dt)][0] for dt in steps], "o" + style, label=mode
            )
        for ax, title in zip(
            axes, ("crash episodes: peak force vs 0.25 ms", "suite contact episodes: median peak vs 0.25 ms")
        ):
            ax.axhspan(-100 * TOLERANCE, 100 * TOLERANCE, color="g", alpha=0.1)
            ax.set_xlabel("physics step (ms)")
            ax.set_ylabel("%")
            ax.set_title(title, fontsize=9)
            ax.legend(fontsize=7)
        fig.tight_layout()
        args.out.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(args.out, dpi=110)
        print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
