# The default recipe (from_reward.yaml: PPO on SoftArmHRCGain-v0 from the reward alone) with
# force-limited people (people.drive.mode: force_limited: body parts of their ISO/TS 15066
# effective mass that press with at most their drive's force), the alternative of the open
# decision on the people model (docs/benchmarks.md, "People as bodies with a strength").
# Pilot of 2026-12-25, pre-registered in docs/training.md.
base: from_reward.yaml
env:
  people: {drive: {mode: force_limited}}
