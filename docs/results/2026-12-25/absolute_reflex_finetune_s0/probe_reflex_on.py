"""The reflex probe of docs/benchmarks.md (Absolute, "an action that yields to a felt touch"): the
pilot's selected model with its reflex entry held at r = 1 at every decision (gain 0.5 from the
run's env.yaml), on the 221-episode held-out suite, tabled against the model as it acts.

    python docs/results/2026-12-25/absolute_reflex_finetune_s0/probe_reflex_on.py RUN OUT
"""

import sys
from pathlib import Path

from agents.evaluation.episodes import cases, evaluate
from agents.evaluation.suite import write_table
from agents.policies.loading import load_policy
from softarm_env.config import load_config


class ReflexOn:
    """policy's actions with the last (reflex) entry set to 1."""

    def __init__(self, policy):
        self.policy = policy

    def predict(self, obs, state=None, episode_start=None, deterministic=True):
        action, state = self.policy.predict(obs, state, episode_start, deterministic)
        action = action.copy()
        action[..., -1] = 1.0
        return action, state


if __name__ == "__main__":
    run, out = Path(sys.argv[1]), Path(sys.argv[2])
    env_cfg = load_config(run / "env.yaml")
    model, env_cfg = load_policy(str(run / "best_model.zip"), env_cfg)
    suite = cases("test", 200, 3)
    rows = {"model, r = 1": evaluate(ReflexOn(model), env_cfg, suite, "r = 1")}
    print(write_table(rows, out))
