# python -m agents.sweep --config configs/sweep/bench_reach_sac_quiet.yaml
# The benchmark's SAC row on SoftArmHRCReach-v0 with the actor's initial noise at std 0.22
# (configs/train/reach_sac_quiet.yaml: the SAC row's settings with sac.initial_log_std -1.5),
# 300k control steps, 3 seeds, each trial one env on one core, then its selected model on 100
# held-out episodes (nobody present).
name: bench_reach_sac_quiet
train_config: configs/train/reach_sac_quiet.yaml
seeds: [0, 1, 2]
cpus_per_trial: 1
max_concurrent_trials: 1
suite_episodes: 100
suite_per_named: 0
