# python -m agents.sweep --config configs/sweep/ppo_search.yaml
# An Optuna search over PPO's learning rate and the residual scale: 8 samples, 2 seeds each,
# minimising the held-out suite's mean impulse.
name: ppo_search
train_config: configs/train/additive_residual.yaml
overrides: {n_envs: 1, vec_env: dummy, total_timesteps: 50000, eval_freq_steps: 25000, checkpoint_freq_steps: 25000}
seeds: [0, 1]
search:
  num_samples: 8
  metric: impulse_ns
  mode: min
  space:
    ppo.learning_rate: {loguniform: [0.00003, 0.001]}
    env.controller.residual_scale: {uniform: [0.1, 0.5]}
