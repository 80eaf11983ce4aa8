"""Where a policy's impulse is delivered: per control step, by what the touching people's
motion clocks were doing during that step (docs/benchmarks.md, "Where the impulse is").

A person who touches the arm with at least people.withdrawal.trigger_force_n stands still from
the next control step for reaction_delay_s ("blocked": posed kinematically where the step that
felt the contact left them, however deep that is), then runs back ("retreating"). Every other
step is "no_reaction" (a person approaching, passing or resting, who is not withdrawing: one at
rest does not withdraw). The table sums each policy's impulse over
the held-out suite's episodes by that phase.

    python bench/blocked_impulse.py --env-config runs/from_reward_sac_s1/env.yaml \\
        --policy baseline --policy runs/from_reward_sac_s1/best_model.zip --out results/blocked.csv

--out: one row per episode and phase (impulse, peak force, control steps in contact).
"""

from __future__ import annotations

import argparse
import csv
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from agents.evaluation.episodes import cases, evaluate  # noqa: E402
from agents.policies.loading import load_policy  # noqa: E402
from softarm_env.config import load_config  # noqa: E402
from softarm_env.files import open_atomically  # noqa: E402

PHASES = ("no_reaction", "blocked", "retreating")


def phase_of(clocks) -> str:
    """The phase of a control step from the people's motion clocks at its start (every
    person's: the scenarios have one person each; a table's contact goes to that person's)."""
    if any(c.rate == 0.0 and c.schedule and c.schedule[0][1] == -1.0 for c in clocks):
        return "blocked"
    if any(c.rate == -1.0 for c in clocks):
        return "retreating"
    return "no_reaction"


class PhaseRecorder:
    """Wraps an env's ImpactMonitor.end_step to add each control step's impulse (N s) and
    peak force (N) to the phase the people were in during that step."""

    def __init__(self) -> None:
        self.totals: dict[str, list[float]] = {}

    def reset(self) -> None:
        self.totals = {p: [0.0, 0.0, 0] for p in PHASES}  # impulse, peak, steps in contact

    def install(self, env) -> None:
        base = env.unwrapped
        if getattr(base.impact, "_phase_recorder", None) is self:
            return
        end_step = base.impact.end_step

        def recorded_end_step():
            out = end_step()
            if out["peak_contact_force_n"] > 0.0:
                t = self.totals[phase_of(base.people.clocks)]
                t[0] += out["impulse_ns"]
                t[1] = max(t[1], out["peak_contact_force_n"])
                t[2] += 1
            return out

        base.impact.end_step = recorded_end_step
        base.impact._phase_recorder = self


def main(argv: list[str] | None = None) -> list[dict]:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--policy", action="append", required=True, help="repeatable; agents.suite's specs")
    parser.add_argument("--env-config", default=None, help="env config YAML (a run's env.yaml)")
    parser.add_argument("--episodes", type=int, default=200, help="random episodes of the test split")
    parser.add_argument("--per-named", type=int, default=3, help="episodes per named scenario")
    parser.add_argument("--out", type=Path, default=None, help="CSV, one row per episode and phase")
    args = parser.parse_args(argv)
    if args.out is not None and args.out.exists():
        raise SystemExit(f"refusing to overwrite {args.out}")
    cfg = load_config(args.env_config)
    suite_cases = cases("test", args.episodes, args.per_named)
    out_rows: list[dict] = []
    print(f"| policy | episodes | {' | '.join(f'{p} (N s)' for p in PHASES)} | total (N s) |")
    print("|---|---|" + "---|" * (len(PHASES) + 1))
    for spec in args.policy:
        policy, run_cfg = load_policy(spec, cfg)
        recorder = PhaseRecorder()

        def hook(env, obs, info, recorder=recorder):
            if "impulse_ns" not in info:  # after a reset
                recorder.install(env)
                recorder.reset()

        def after(env, row, recorder=recorder):
            for phase, (impulse, peak, steps) in recorder.totals.items():
                out_rows.append(
                    {"policy": spec, "suite_scenario": row["suite_scenario"], "seed": row["seed"], "phase": phase,
                     "impulse_ns": impulse, "peak_force_n": peak, "contact_steps": steps, "episode_impulse_ns": row["impulse_ns"]}
                )  # fmt: skip

        rows = evaluate(policy, run_cfg, suite_cases, spec, hook=hook, after=after)
        mine = [r for r in out_rows if r["policy"] == spec]
        sums = [sum(r["impulse_ns"] for r in mine if r["phase"] == p) for p in PHASES]
        print(f"| {spec} | {len(rows)} | {' | '.join(f'{s:.2f}' for s in sums)} | {sum(r['impulse_ns'] for r in rows):.2f} |")
    if args.out is not None:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        with open_atomically(args.out) as fh:
            w = csv.DictWriter(fh, fieldnames=list(out_rows[0]) if out_rows else ["policy"])
            w.writeheader()
            w.writerows(out_rows)
    return out_rows


if __name__ == "__main__":
    main()
