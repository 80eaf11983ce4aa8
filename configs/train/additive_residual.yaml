# The additive residual recipe (until 2026-12-24 the default of `python train.py`; keys: agents/training/config.py TrainConfig).
# The env trains on the scenario distribution `people.scenario: random` (README: "Training").
algo: ppo
total_timesteps: 150000
seed: 0
n_envs: 2
vec_env: subproc
torch_threads: null       # the learner's torch threads; null: the cores the env workers leave (at least 1)
env_config: ""            # a YAML env config; "" = the defaults
env:                      # overrides on top
  people: {scenario: random}   # the reward is the env default (softarm_env/config.py RewardConfig)
  observation: {info_level: minimal}   # no command or actuator arrays in a step's info: nothing in training reads them
eval_freq_steps: 25000
# model selection on the suite's validation split (seeds disjoint from the test suite's):
# 40 episodes of the training distribution + 1 of each of the 7 named scenarios, 8 s each
eval_episodes: 40
eval_per_named: 1
eval_episode_s: 8.0
success_tolerance: 0.05
checkpoint_freq_steps: 50000
normalize: false         # true: VecNormalize of observations and rewards (statistics saved with each model)
# small, KL-limited updates: with PPO's usual settings (lr 3e-4, clip 0.2, 10 epochs) the
# held-out success fell below the baseline's from the first check on, in three runs
ppo:
  n_steps: 2048
  batch_size: 256
  n_epochs: 5
  learning_rate: 0.0001
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.1
  target_kl: 0.01
  ent_coef: 0.0
  log_std_init: -1.5
  net_arch: [64, 64]
