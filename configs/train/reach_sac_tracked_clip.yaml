# The quiet SAC row's recipe (reach_sac_quiet.yaml) with the tracked-target error slot clipped to
# +-0.1 rad (reach_tracked_clip.yaml's observation). Pilot of 2026-12-25, pre-registered in
# docs/benchmarks.md.
base: reach_sac_quiet.yaml
env:
  observation: {tracked_target_error: true, tracked_target_error_max_rad: 0.1}
