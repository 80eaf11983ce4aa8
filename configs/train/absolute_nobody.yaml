# Ablation A1 of SoftArmHRCAbsolute-v0 (docs/benchmarks.md, "Why Absolute is not learned"):
# absolute.yaml with nobody present, perception on (the stiffness law then softens the arm
# near space the cameras cannot see). Pre-registered 2026-12-25.
base: absolute.yaml
eval_per_named: 0          # the named scenarios have people
env:
  people: {random: {kind_weights: [0.0, 0.0, 0.0, 0.0, 1.0]}}
