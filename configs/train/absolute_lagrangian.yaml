# SoftArmHRCAbsolute-v0 with contact priced by a Lagrange multiplier that starts at 0 (a
# curriculum): absolute_unpriced.yaml (the env's impulse weight 0) with the multiplier raised by dual
# ascent while the training episodes' mean impulse exceeds 0.5 N s (the variant's baseline: 0.80
# on the validation episodes, 0.66 on the suite) and lowered (to 0) while below, slowly (0.5 per
# N s of excess per rollout), so that PPO learns to reach before contact costs. The ablation
# ladder (docs/benchmarks.md, one seed each) points to the price as what stops PPO here: 0.00
# validation success priced at 10 per N s from the start, 0.64 at 300k unpriced.
# 120k decisions = 600k control steps. Pilot of 2026-12-25, pre-registered in docs/benchmarks.md.
base: absolute_unpriced.yaml  # the env's impulse weight 0
total_timesteps: 120000
lagrangian:
  impulse_limit_ns: 0.5
  lr_per_ns: 0.5
  initial: 0.0
