# python -m agents.sweep --config configs/sweep/bench_residual_ppo.yaml
# The benchmark's PPO row on SoftArmHRC-v0 from the reward alone (the residual on the C-force /
# CF-VST baseline, torque and stiffness at 100 Hz; configs/train/residual.yaml: 300k control
# steps), 3 seeds, each trial one env on one core, then its selected model on the 221-episode
# held-out suite (200 of the random distribution, 3 of each named scenario).
name: bench_residual_ppo
train_config: configs/train/residual.yaml
seeds: [0, 1, 2]
cpus_per_trial: 1
max_concurrent_trials: 1
suite_episodes: 200
suite_per_named: 3
