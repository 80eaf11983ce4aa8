# Pilot (issue 21): the residual's torque part fades out near the target, progress slots in
# the observation, state-dependent exploration (gSDE), VecNormalize.
algo: ppo
total_timesteps: 300000
seed: 0
n_envs: 2
vec_env: dummy
env:
  people: {scenario: random}
  controller: {residual_scale: 0.5, residual_fade_rad: 0.3}
  observation: {progress_memory: true}
eval_freq_steps: 50000
eval_episodes: 40
checkpoint_freq_steps: 25000
normalize: true
ppo:
  n_steps: 2048
  batch_size: 256
  n_epochs: 5
  learning_rate: 0.0001
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.1
  target_kl: 0.02
  ent_coef: 0.0
  log_std_init: -1.0
  net_arch: [64, 64]
  use_sde: true
  sde_sample_freq: -1
