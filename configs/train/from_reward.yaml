# The default recipe from the reward alone (no teacher, no cloned actions): PPO on
# SoftArmHRCGain-v0, one C-force gain residual shared by the three joints (the stiffness the
# CF-VST law's), a decision every 5 control steps (20 Hz), wide exploration (log_std_init 0),
# a 2 s horizon. Contact priced so that a typical 0.5 N s contact costs the success bonus
# (impulse weight 60 per N s). From the pilot in docs/benchmarks.md ("what makes the reward
# teach"). Model selection: the highest validation success at no more impulse than the
# baseline's (+0.05 N s).
algo: ppo
env_id: SoftArmHRCGain-v0
total_timesteps: 120000      # decisions = 600k control steps
seed: 0
n_envs: 2
vec_env: subproc
env:
  observation: {info_level: minimal}
  reward: {impulse_weight_per_ns: 60.0}
horizon_s: 2.0
normalize: true
eval_freq_steps: 20000
eval_episodes: 40
eval_per_named: 1
checkpoint_freq_steps: 20000
select_by: success
ppo:
  n_steps: 512
  batch_size: 256
  n_epochs: 10
  learning_rate: 0.0003
  gae_lambda: 0.95
  clip_range: 0.2
  target_kl: null
  ent_coef: 0.0
  log_std_init: 0.0
  net_arch: [64, 64]
