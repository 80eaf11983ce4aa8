# python -m agents.sweep --config configs/sweep/bench_gain_sac.yaml
# The benchmark's SAC row on SoftArmHRCGain-v0 from the reward alone
# (configs/train/from_reward_sac.yaml: 120k decisions = 600k control steps, the PPO row's budget),
# 3 seeds, then each selected model on the 221-episode held-out suite, paired against the baseline.
name: bench_gain_sac
train_config: configs/train/from_reward_sac.yaml
seeds: [0, 1, 2]
cpus_per_trial: 2
max_concurrent_trials: 1
suite_episodes: 200
suite_per_named: 3
