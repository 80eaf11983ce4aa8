# python -m agents.sweep --config configs/sweep/bench_absolute_ppo.yaml
# The benchmark's PPO row on SoftArmHRCAbsolute-v0 from the reward alone
# (configs/train/absolute.yaml: 60k decisions = 300k control steps, the Reach rows' budget), 3 seeds,
# each trial one env on one core, then its selected model on the 221-episode held-out suite
# (200 of the random distribution, 3 of each named scenario). The pre-registered pilot (seed 0
# through train.py, then agents.suite paired against the variant's baseline: docs/training.md)
# comes first; seeds 1-2 only if it learns the task.
name: bench_absolute_ppo
train_config: configs/train/absolute.yaml
seeds: [0, 1, 2]
cpus_per_trial: 1
max_concurrent_trials: 1
suite_episodes: 200
suite_per_named: 3
