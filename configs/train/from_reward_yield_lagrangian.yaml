# from_reward_yield.yaml (the reflex entry at gain 1.0, no latch, the observer) with the impulse
# as a constraint instead of the fixed price of 60 per N s: the env's 10 per N s plus a Lagrange
# multiplier by dual ascent toward 0.4 N s per training episode (about 0.8 of the baseline's
# mean on this distribution), starting at 50 (the fixed price's level), a quarter of the first
# Lagrangian pilot's dual step (the rollouts' impulse is heavy-tailed: docs/training.md).
# Pilot of 2026-12-24, pre-registered in docs/training.md.
base: from_reward_yield.yaml
env:
  reward: {impulse_weight_per_ns: 10.0}
lagrangian:
  impulse_limit_ns: 0.4
  lr_per_ns: 5.0
  initial: 50.0
