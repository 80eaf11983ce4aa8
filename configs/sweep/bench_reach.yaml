# python -m agents.sweep --config configs/sweep/bench_reach.yaml
# The benchmark's PPO row on SoftArmHRCReach-v0 from the reward alone
# (configs/train/reach.yaml: 60k decisions = 300k control steps), 3 seeds, each trial one env on
# one core, then its selected model on 100 held-out episodes (nobody present). The SAC row:
# bench_reach_sac.yaml, the same budget.
# Its row on the preset since 2026-12-25 (the tracked-target error slot) is PPO's 1.00, 1.00, 1.00;
# the rows before it: add env: {observation: {tracked_target_error: false, tracked_target_error_max_rad: 0.0}}
# to `overrides` (docs/benchmarks.md).
name: bench_reach
train_config: configs/train/reach.yaml
seeds: [0, 1, 2]
cpus_per_trial: 1
max_concurrent_trials: 1
suite_episodes: 100
suite_per_named: 0
