# Ablation A0 of SoftArmHRCAbsolute-v0 (docs/benchmarks.md, "Why Absolute is not learned"):
# absolute_nobody.yaml (nobody present) with perception off, so the task is Reach's plus the
# Absolute preset's four learner slots (progress memory, the seen-person distance).
# Pre-registered 2026-12-25.
base: absolute_nobody.yaml
env:
  perception: {enabled: false}
