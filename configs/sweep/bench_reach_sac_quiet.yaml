# python -m agents.sweep --config configs/sweep/bench_reach_sac_quiet.yaml
# The benchmark's SAC row on SoftArmHRCReach-v0 with the actor's initial noise at std 0.22
# (configs/train/reach_sac_quiet.yaml: the SAC row's settings with sac.initial_log_std -1.5),
# 300k control steps, 3 seeds, each trial one env on one core, then its selected model on 100
# held-out episodes (nobody present).
# On the preset since 2026-12-25 its row is 1.00, 1.00, 1.00 (docs/benchmarks.md). Its first
# rows there ran on the variant's preset before the tracked-target error slot
# (2026-12-25); to reproduce them add to `overrides`: env: {observation: {tracked_target_error: false,
# tracked_target_error_max_rad: 0.0}} (or run at commit 33d74d0).
name: bench_reach_sac_quiet
train_config: configs/train/reach_sac_quiet.yaml
seeds: [0, 1, 2]
cpus_per_trial: 1
max_concurrent_trials: 1
suite_episodes: 100
suite_per_named: 0
