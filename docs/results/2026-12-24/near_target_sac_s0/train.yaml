algo: sac
total_timesteps: 150000
seed: 0
n_envs: 1
vec_env: dummy
torch_threads: null
env_id: SoftArmHRC-v0
env_config: ''
env:
  people:
    scenario: random
  observation:
    info_level: minimal
    progress_memory: true
    seen_person_distance: true
    seen_person_distance_max_m: 0.3
  controller:
    residual_torque: cforce_gain
    contact_latch_s: 0.3
    residual_reflex_gain: 0.3
    reflex_after_latch: true
    external_torque: observer
  reward:
    impulse_weight_per_ns: 60.0
horizon_s: 0.0
eval_freq_steps: 25000
eval_episodes: 30
eval_per_named: 1
eval_episode_s: 8.0
success_tolerance: 0.05
select_by: success
checkpoint_freq_steps: 25000
normalize: true
ppo:
  n_steps: 2048
  batch_size: 256
  n_epochs: 5
  learning_rate: 0.0001
  gamma: 0.995
  gae_lambda: 0.95
  clip_range: 0.1
  target_kl: 0.01
  ent_coef: 0.0
  log_std_init: -3.0
  net_arch:
  - 64
  - 64
  use_sde: true
  sde_sample_freq: 50
sac:
  learning_rate: 0.0001
  ent_coef: auto_0.01
  buffer_size: 300000
  batch_size: 256
  learning_starts: 0
  gamma: 0.995
  # written as log_std_init by commit ebe14a0, where that key set the actor's starting noise
  initial_log_std: -3.0
  net_arch:
  - 64
  - 64
tqc:
  learning_rate: 0.0003
  ent_coef: auto
  buffer_size: 200000
  batch_size: 256
  learning_starts: 2000
  gamma: 0.99
  initial_log_std: null
  net_arch:
  - 64
  - 64
  n_quantiles: 25
  top_quantiles_to_drop_per_net: 2
  n_critics: 2
warm_start:
  teacher: escape:0.5:0:0.05:1.0
  steps: 30000
  epochs: 40
  batch_size: 256
  learning_rate: 0.001
  dagger_rounds: 0
  dagger_steps: 15000
  critic_steps: 20000
lagrangian:
  impulse_limit_ns: 0.0
  lr_per_ns: 20.0
  initial: 0.0
progress_bar: true
