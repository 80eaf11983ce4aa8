algo: ppo
total_timesteps: 300000
seed: 2
n_envs: 1
vec_env: dummy
torch_threads: null
env_id: SoftArmHRC-v0
env_config: ''
env:
  observation:
    info_level: minimal
  people:
    scenario: random
horizon_s: 2.0
eval_freq_steps: 50000
eval_episodes: 40
eval_per_named: 3
eval_episode_s: 8.0
success_tolerance: 0.05
select_by: success
checkpoint_freq_steps: 50000
normalize: true
ppo:
  n_steps: 1024
  batch_size: 64
  n_epochs: 10
  learning_rate: 0.0003
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  target_kl: null
  ent_coef: 0.0
  log_std_init: -1.0
  net_arch:
  - 64
  - 64
  use_sde: false
  sde_sample_freq: -1
sac:
  learning_rate: 0.0003
  ent_coef: auto
  buffer_size: 300000
  batch_size: 256
  learning_starts: 1000
  train_freq: 5
  gradient_steps: 1
  gamma: 0.99
  initial_log_std: null
  net_arch:
  - 256
  - 256
tqc:
  learning_rate: 0.0003
  ent_coef: auto
  buffer_size: 300000
  batch_size: 256
  learning_starts: 1000
  train_freq: 5
  gradient_steps: 1
  gamma: 0.99
  initial_log_std: null
  net_arch:
  - 256
  - 256
  n_quantiles: 25
  top_quantiles_to_drop_per_net: 2
  n_critics: 2
warm_start:
  teacher: ''
  steps: 30000
  epochs: 40
  batch_size: 256
  learning_rate: 0.001
  dagger_rounds: 0
  dagger_steps: 10000
  critic_steps: 5000
  model: ''
  new_entry_mean: 0.0
lagrangian:
  impulse_limit_ns: 0.0
  lr_per_ns: 20.0
  initial: 0.0
progress_bar: true
