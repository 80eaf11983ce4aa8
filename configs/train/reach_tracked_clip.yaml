# reach_tracked.yaml with the tracked-target error slot clipped to +-0.1 rad
# (observation.tracked_target_error_max_rad), so that after normalisation the slot resolves the
# last centimetres: reach_tracked.yaml's deterministic policy sends 0.00-0.01 at tracked errors
# of 0.03-0.17 rad, where the increment that reaches is 1 (docs/benchmarks.md).
# Pilot of 2026-12-25, pre-registered in docs/benchmarks.md.
base: reach_tracked.yaml
env:
  observation: {tracked_target_error_max_rad: 0.1}
