"""Reactions to a felt contact, tried on top of a policy, on the validation episodes where
someone was touched: what reacting to contact could buy (docs/training.md, "The contact
latch"). An experiment, not a controller: the reaction reads the step's contact force from
`info`; the reflex is the env's own (controller.residual_reflex_gain, the policy's reflex
entry at 1), which reads the contact points from pybullet (an ideal external-torque sensor,
which a momentum observer or a VSA's deflection approximates on the real arm).

    python bench/contact_reactions.py --episodes results/latch-val/episodes.csv
        [--policy escape:0.5:0:0.05 | baseline] [--reactions none soft reflex0.3 latch0.3 ...]

--episodes: an `agents.suite` episodes.csv of the validation split; the episodes in which
any of its policies touched anyone are run again, under each reaction, with the same seeds.
Prints success, mean impulse and mean peak force per reaction, and each episode's impulse.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np
import pandas as pd

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from agents.evaluation.episodes import SPLIT_SEEDS, Case, evaluate  # noqa: E402
from agents.policies.baselines import EscapePolicy, escape_overrides  # noqa: E402
from softarm_env.config import load_config  # noqa: E402

HOLD_S = 0.3  # a reaction lasts this long after the last step with contact (the reflex's too)
# name -> (C-force gain action on contact, stiffness action on contact, the env's reflex gain,
#          no escaping for this long after a contact (s), latch after this long unbroken (s))
REACTIONS = {
    "none": (None, None, 0.0, 0.0, 0.0),
    "soft": (None, -1.0, 0.0, 0.0, 0.0),
    "soft0.5": (None, -0.5, 0.0, 0.0, 0.0),
    "stiff": (None, 1.0, 0.0, 0.0, 0.0),
    "gain2": (-1.0, None, 0.0, 0.0, 0.0),
    "gain2soft": (-1.0, -1.0, 0.0, 0.0, 0.0),
    "reflex0.3": (None, None, 0.3, 0.0, 0.0),
    "reflex1": (None, None, 1.0, 0.0, 0.0),
    "noescape1": (None, None, 0.0, 1.0, 0.0),
    "latch0.3": (None, None, 0.0, 0.0, 0.3),
}


class Reacting:
    """A policy (BaselinePolicy or EscapePolicy) with a reaction to felt contact."""

    def __init__(self, policy, gain, stiffness, no_escape_s, latch_s) -> None:
        self.policy, self.gain, self.stiffness = policy, gain, stiffness
        self.no_escape_s, self.latch_s = no_escape_s, latch_s
        self._reset()

    def _reset(self) -> None:
        self.since_s, self.run_s, self.latched = np.inf, 0.0, False

    def hook(self, env, obs, info) -> None:
        if "impulse_ns" not in info:  # a reset
            self._reset()
            return
        dt = env.unwrapped.dt
        touched = info["peak_contact_force_n"] > 0
        self.since_s, self.run_s = (0.0, self.run_s + dt) if touched else (self.since_s + dt, 0.0)
        self.latched |= bool(self.latch_s) and self.run_s >= self.latch_s - 1e-9

    def predict(self, obs, state=None, episode_start=None, deterministic=True):
        a = self.policy.action(obs)
        if self.latched or self.since_s < self.no_escape_s:
            a[:3] = 0.0
        if self.since_s < HOLD_S:
            if self.gain is not None:
                a[:3] = self.gain
            if self.stiffness is not None:
                a[3:6] = self.stiffness
        return a, state


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--episodes", type=Path, required=True, help="an agents.suite episodes.csv (validation split)")
    parser.add_argument("--policy", choices=("escape:0.5:0:0.05", "baseline"), default="escape:0.5:0:0.05")
    parser.add_argument("--reactions", nargs="+", choices=tuple(REACTIONS), default=["none", "soft", "reflex0.3", "latch0.3"])
    args = parser.parse_args(argv)
    rows = pd.read_csv(args.episodes)
    named0 = SPLIT_SEEDS["validation"][1]
    if rows.seed.min() < SPLIT_SEEDS["validation"][0] or rows.seed.max() >= SPLIT_SEEDS["test"][0]:
        raise SystemExit(f"--episodes {args.episodes}: not the validation split's seeds; choose on validation only")
    touched = rows[rows.impulse_ns > 0].drop_duplicates("seed").sort_values("seed")
    cases = [Case("random" if s < named0 else sc, int(s)) for s, sc in zip(touched.seed, touched.suite_scenario)]
    table = {}
    for name in args.reactions:
        gain, stiffness, reflex_gain, no_escape_s, latch_s = REACTIONS[name]
        overrides = escape_overrides(0.05)
        cfg = load_config(
            None,
            {
                **overrides,
                "controller": {**overrides["controller"], "residual_reflex_gain": reflex_gain, "reflex_hold_s": HOLD_S},
            },
        )
        # the baseline: the rule that never escapes (it sets the reflex entry if the env has one)
        base = EscapePolicy(cfg, 0.5 if args.policy.startswith("escape") else math.inf, 0.0, 0.05)
        policy = Reacting(base, gain, stiffness, no_escape_s, latch_s)
        out = pd.DataFrame(evaluate(policy, cfg, cases, name=name, hook=policy.hook))
        table[name] = out.set_index("seed")
        print(
            f"{name:12s} episodes {len(out)}  success {out.success.mean():.3f}  impulse {out.impulse_ns.mean():.2f} N s  "
            f"peak {out.peak_force_n.mean():.1f} N"
        )
    print(pd.DataFrame({n: t.impulse_ns.round(2) for n, t in table.items()}).to_string())
    print(f"reproduce: python bench/contact_reactions.py {' '.join(sys.argv[1:] if argv is None else argv)}")


if __name__ == "__main__":
    main()
