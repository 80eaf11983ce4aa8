# python -m agents.sweep --config configs/sweep/bench_absolute_ppo.yaml
# The benchmark's PPO row on SoftArmHRCAbsolute-v0 from the reward alone
# (configs/train/absolute.yaml: 60k decisions = 300k control steps, the Reach rows' budget), 3 seeds,
# each trial one env on one core, then its selected model on the 221-episode held-out suite
# (200 of the random distribution, 3 of each named scenario). The pre-registered pilot (seed 0
# through train.py, then agents.suite paired against the variant's baseline: docs/training.md)
# comes first; seeds 1-2 only if it learns the task.
# Its rows in docs/benchmarks.md ran on the variant's preset before the tracked-target error slot
# (2026-12-25); to reproduce them add to `overrides`: env: {observation: {tracked_target_error: false,
# tracked_target_error_max_rad: 0.0}} (or run at commit 33d74d0).
name: bench_absolute_ppo
train_config: configs/train/absolute.yaml
seeds: [0, 1, 2]
cpus_per_trial: 1
max_concurrent_trials: 1
suite_episodes: 200
suite_per_named: 3
