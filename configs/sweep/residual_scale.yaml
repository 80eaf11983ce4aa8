# python -m agents.sweep --config configs/sweep/residual_scale.yaml
# The training default (configs/train/additive_residual.yaml) at two residual scales, three seeds each;
# each trial trains with one env (cpus_per_trial 1), so a 2-core machine runs two at once.
name: residual_scale
train_config: configs/train/additive_residual.yaml
overrides:
  n_envs: 1
  vec_env: dummy
  total_timesteps: 50000
  eval_freq_steps: 25000
  checkpoint_freq_steps: 25000
grid:
  env.controller.residual_scale: [0.15, 0.3]
seeds: [0, 1, 2]
cpus_per_trial: 1
suite_episodes: 20
suite_per_named: 1
