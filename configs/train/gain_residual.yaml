# Issue 21's recipe: the residual acts on the C-force's gain per joint (1 - a_j) and on the
# stiffness, with the progress slots in the observation, so that exploring changes how much
# the arm avoids and never pushes it around; the policy can learn to trust the C-obstacle
# less once the arm has stopped making progress (a hand-written rule in this action space,
# `--policy escape`, measures what it can buy). Exploration is state-dependent (gSDE): at a
# standing, stuck state the noise is a steady change of the gain for sde_sample_freq steps,
# which white noise per step cannot give (learning notes); log_std_init -2 since gSDE's
# noise sums over the 64 features. Model selection: the highest validation success at no
# more impulse than the baseline's.
algo: ppo
total_timesteps: 1000000
seed: 0
n_envs: 1
vec_env: dummy
env:
  people: {scenario: random}
  observation: {info_level: minimal, progress_memory: true}
  controller: {residual_torque: cforce_gain}
eval_freq_steps: 50000
eval_episodes: 30
eval_per_named: 1
checkpoint_freq_steps: 25000
normalize: true
select_by: success
ppo:
  n_steps: 2048
  batch_size: 256
  n_epochs: 10
  learning_rate: 0.0003
  gamma: 0.995
  gae_lambda: 0.95
  clip_range: 0.2
  target_kl: 0.03
  ent_coef: 0.0
  log_std_init: -2.0
  net_arch: [64, 64]
  use_sde: true
  sde_sample_freq: 50
