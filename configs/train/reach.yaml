# The sanity task SoftArmHRCReach-v0 from the reward alone (nobody present, no perception,
# increments of the joint-position target at 20 Hz): the recipe of the benchmark's PPO, SAC and TQC rows
# (docs/benchmarks.md; `algo` picks the section). 60k decisions = 300k control steps.
algo: ppo
env_id: SoftArmHRCReach-v0
total_timesteps: 60000
seed: 0
n_envs: 1
vec_env: dummy
env:
  observation: {info_level: minimal}
horizon_s: 2.0
normalize: true
eval_freq_steps: 10000
eval_episodes: 40
eval_per_named: 0          # the named scenarios have people; this task has none
checkpoint_freq_steps: 10000
select_by: success
ppo:
  n_steps: 1024
  batch_size: 64
  n_epochs: 10
  learning_rate: 0.0003
  gae_lambda: 0.95
  clip_range: 0.2
  target_kl: null
  ent_coef: 0.0
  log_std_init: -1.0
  net_arch: [64, 64]
sac: &off_policy
  learning_rate: 0.0003
  buffer_size: 300000
  batch_size: 256
  learning_starts: 1000
  net_arch: [256, 256]
tqc: *off_policy           # SAC's settings, with TQC's own defaults (25 quantiles, 2 dropped per net, 2 critics)
