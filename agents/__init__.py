"""Everything that runs a policy on the SoftArm environments, in four subpackages, each
importing only those before it: policies (the baselines and the one policy loader),
evaluation (episodes, the held-out suite, headroom, rollout, videos, Minari datasets), training
(config, run, warm start, the Lagrangian constraint, sweeps, RL Zoo files) and paper (the paper's reproduction). The modules at this level are the
commands (`python -m agents.suite`, ...), each a thin call of its subpackage's `main`.

`agents.BaselinePolicy`, `agents.baseline_overrides` and `agents.arimoto_overrides` are
agents.policies.baselines' (for `import agents` in a notebook)."""

from .policies.baselines import BaselinePolicy, arimoto_overrides, baseline_overrides

__all__ = ["BaselinePolicy", "arimoto_overrides", "baseline_overrides"]
