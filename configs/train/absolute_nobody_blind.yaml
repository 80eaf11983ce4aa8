# Ablation A0 of SoftArmHRCAbsolute-v0 (docs/benchmarks.md, "Why Absolute is not learned"):
# absolute.yaml with nobody present and perception off, so the task is Reach's plus the
# Absolute preset's four learner slots (progress memory, the seen-person distance).
# Pre-registered 2026-12-25.
base: absolute.yaml
eval_per_named: 0          # the named scenarios have people
env:
  people: {random: {kind_weights: [0.0, 0.0, 0.0, 0.0, 1.0]}}
  perception: {enabled: false}
