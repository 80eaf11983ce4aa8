"""Reactions to a felt contact, tried on top of a policy, on the validation episodes where
someone was touched: what reacting to contact could buy (docs/training.md, "The contact
latch"). An experiment, not a controller: the reaction reads the step's contact force from
`info` and, for the reflex, the contact points from pybullet (a perfect external-torque
sensor, which a momentum observer or a VSA's deflection approximates on the real arm).

    python bench/contact_reactions.py --episodes results/latch-val/episodes.csv
        [--policy escape:0.5:0:0.05 | baseline] [--reactions none soft reflex0.3 latch0.3 ...]

--episodes: an `agents.suite` episodes.csv of the validation split; the episodes in which
any of its policies touched anyone are run again, under each reaction, with the same seeds.
Prints success, mean impulse and mean peak force per reaction, and each episode's impulse.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pybullet as pb

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from agents.baselines import BaselinePolicy, EscapePolicy, escape_overrides  # noqa: E402
from agents.episodes import SPLIT_SEEDS, Case, evaluate  # noqa: E402
from softarm_env.config import load_config  # noqa: E402

HOLD_S = 0.3  # a reaction lasts this long after the last step with contact
# name -> (C-force gain action on contact, stiffness action on contact, torque reflex gain,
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


def external_torque_nm(env) -> np.ndarray:
    """Joint torques (3,) N*m of the arm's contact forces at the last substep (sum of J^T f
    over contact points, normal and friction forces)."""
    u = env.unwrapped
    cid, arm = u.sim.client._client, u.robot.body.body_id
    tau = np.zeros(3)
    contacts = pb.getContactPoints(bodyA=arm, physicsClientId=cid)
    if not contacts:
        return tau
    axes, origins = [], []  # each joint's axis and origin in the world frame, once per call
    for j in range(3):
        state = pb.getLinkState(arm, j, computeForwardKinematics=True, physicsClientId=cid)
        rotation = np.array(pb.getMatrixFromQuaternion(state[5])).reshape(3, 3)
        axes.append(rotation @ np.array(pb.getJointInfo(arm, j, physicsClientId=cid)[13]))
        origins.append(np.array(state[4]))
    for c in contacts:
        link, point = c[3], np.array(c[5])
        force = c[9] * np.array(c[7]) + c[10] * np.array(c[11]) + c[12] * np.array(c[13])
        for j in range(min(link + 1, 3)):
            tau[j] += np.cross(axes[j], point - origins[j]) @ force
    return tau


class Reacting:
    """A policy (BaselinePolicy or EscapePolicy) with a reaction to felt contact."""

    def __init__(self, policy, gain, stiffness, reflex_gain, no_escape_s, latch_s) -> None:
        self.policy, self.gain, self.stiffness = policy, gain, stiffness
        self.reflex_gain, self.no_escape_s, self.latch_s = reflex_gain, no_escape_s, latch_s
        self.patched = None
        self._reset()

    def _reset(self) -> None:
        self.since_s, self.run_s, self.latched, self.tau = np.inf, 0.0, False, np.zeros(3)

    def hook(self, env, obs, info) -> None:
        if "impulse_ns" not in info:  # a reset
            self._reset()
            if self.reflex_gain and self.patched is not env:
                self._patch(env)
            return
        dt = env.unwrapped.dt
        touched = info["peak_contact_force_n"] > 0
        self.since_s, self.run_s = (0.0, self.run_s + dt) if touched else (self.since_s + dt, 0.0)
        self.latched |= bool(self.latch_s) and self.run_s >= self.latch_s - 1e-9
        if self.reflex_gain:
            self.tau = external_torque_nm(env) if touched else self.tau

    def _patch(self, env) -> None:
        """Add reflex_gain * the felt external torque to the torque command while reacting."""
        u, mix = env.unwrapped, env.unwrapped.codec.mix

        def mixed(*args, **kwargs):
            command = mix(*args, **kwargs)
            if self.since_s < HOLD_S:
                command[:3] = np.clip(command[:3] + self.reflex_gain * self.tau / u.robot.vsa.max_torque_nm, -1, 1)
            return command

        u.codec.mix, self.patched = mixed, env

    def predict(self, obs, state=None, episode_start=None, deterministic=True):
        a = self.policy.action(obs)
        if self.latched or self.since_s < self.no_escape_s:
            a[:3] = 0.0
        if self.since_s < HOLD_S:
            if self.gain is not None:
                a[:3] = self.gain
            if self.stiffness is not None:
                a[3:] = self.stiffness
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
    cfg = load_config(None, escape_overrides(0.05))
    table = {}
    for name in args.reactions:
        base = EscapePolicy(cfg, 0.5, 0.0, 0.05) if args.policy.startswith("escape") else BaselinePolicy(cfg)
        policy = Reacting(base, *REACTIONS[name])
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
