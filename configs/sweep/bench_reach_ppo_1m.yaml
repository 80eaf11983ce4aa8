# python -m agents.sweep --config configs/sweep/bench_reach_ppo_1m.yaml
# The benchmark's PPO row on SoftArmHRCReach-v0 at 1M control steps (200k decisions):
# configs/train/reach.yaml with only the budget changed, 3 seeds, each trial one env on one core,
# then its selected model on 100 held-out episodes (nobody present). (The 2026-12-24 runs of this
# row ran the same config through train.py, the sweep's code path, docs/benchmarks.md.)
# Its rows in docs/benchmarks.md ran on the variant's preset before the tracked-target error slot
# (2026-12-25); to reproduce them add to `overrides`: env: {observation: {tracked_target_error: false,
# tracked_target_error_max_rad: 0.0}} (or run at commit 33d74d0).
name: bench_reach_ppo_1m
train_config: configs/train/reach.yaml
overrides:
  total_timesteps: 200000
seeds: [0, 1, 2]
cpus_per_trial: 1
max_concurrent_trials: 2
suite_episodes: 100
suite_per_named: 0
