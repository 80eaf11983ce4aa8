# The benchmark's SAC row with less initial noise (reach_sac_quiet.yaml) and the tracked-target
# error slot of reach_tracked.yaml. Pilot of 2026-12-25, pre-registered in docs/benchmarks.md.
base: reach_sac_quiet.yaml
env:
  observation: {tracked_target_error: true, tracked_target_error_max_rad: 0.0}  # the preset clips it now; this pilot did not
