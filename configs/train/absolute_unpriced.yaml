# Ablation A2 of SoftArmHRCAbsolute-v0 (docs/benchmarks.md, "Why Absolute is not learned"):
# absolute.yaml with contact not priced (impulse weight 0), people and perception as in the
# variant. Pre-registered 2026-12-25.
base: absolute.yaml
env:
  reward: {impulse_weight_per_ns: 0.0}
