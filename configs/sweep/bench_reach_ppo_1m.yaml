# python -m agents.sweep --config configs/sweep/bench_reach_ppo_1m.yaml
# The benchmark's PPO row on SoftArmHRCReach-v0 at 1M control steps (200k decisions):
# configs/train/reach.yaml with only the budget changed, 3 seeds, each trial one env on one core,
# then its selected model on 100 held-out episodes (nobody present). (The 2026-12-24 runs of this
# row ran the same config through train.py, the sweep's code path, docs/benchmarks.md.)
name: bench_reach_ppo_1m
train_config: configs/train/reach.yaml
overrides:
  total_timesteps: 200000
seeds: [0, 1, 2]
cpus_per_trial: 1
max_concurrent_trials: 2
suite_episodes: 100
suite_per_named: 0
