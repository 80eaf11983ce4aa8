# python -m agents.sweep --config configs/sweep/bench_reach_recurrent_ppo.yaml
# The benchmark's RecurrentPPO row on SoftArmHRCReach-v0 from the reward alone
# (configs/train/reach_recurrent_ppo.yaml: 60k decisions = 300k control steps), 3 seeds, each
# trial one env on one core, then its selected model on 100 held-out episodes (nobody present).
name: bench_reach_recurrent_ppo
train_config: configs/train/reach_recurrent_ppo.yaml
seeds: [0, 1, 2]
cpus_per_trial: 1
max_concurrent_trials: 1
suite_episodes: 100
suite_per_named: 0
