name: bench_reach_sac
train_config: configs/train/reach_sac.yaml
overrides: {}
grid: {}
seeds:
- 0
- 1
- 2
search: null
cpus_per_trial: 1.0
max_concurrent_trials: 1
suite_episodes: 100
suite_per_named: 0
