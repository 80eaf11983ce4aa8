# python -m agents.sweep --config configs/sweep/bench_reach.yaml
# The benchmark's sanity rows: PPO and SAC from the reward alone on SoftArmHRCReach-v0
# (configs/train/reach.yaml: 60k decisions = 300k control steps), 3 seeds each, each trial
# one env on one core, then its selected model on 100 held-out episodes (nobody present).
name: bench_reach
train_config: configs/train/reach.yaml
grid:
  algo: [ppo, sac]
seeds: [0, 1, 2]
cpus_per_trial: 1
max_concurrent_trials: 1
suite_episodes: 100
suite_per_named: 0
