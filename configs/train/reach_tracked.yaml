# The benchmark's PPO row on SoftArmHRCReach-v0 (reach.yaml) with one more observation slot:
# the task's target minus the target the arm's PD tracks (observation.tracked_target_error).
# The increment that reaches is clip(that / joint_delta_max_rad); without the slot a policy must
# form it from three slots (the target error, q and the tracked target), and the Reach rows'
# deterministic policies stop 0.05-0.17 rad short with an action near 0 (docs/benchmarks.md).
# Pilot of 2026-12-25, pre-registered in docs/benchmarks.md.
base: reach.yaml
env:
  observation: {tracked_target_error: true, tracked_target_error_max_rad: 0.0}  # the preset clips it now; pilot 1 did not
