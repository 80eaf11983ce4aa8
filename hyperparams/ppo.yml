# RL Baselines3 Zoo hyperparameters (ppo) of the package's recipes, written by
# `python -m agents.training.zoo --write` from the training configs (tests check they agree):
#   pip install -e ".[zoo]"
#   SoftArmHRC-v0 (configs/train/residual.yaml):
#     python -m rl_zoo3.train --algo ppo --env SoftArmHRC-v0 --gym-packages softarm_env -conf hyperparams/ppo.yml
#         --env-kwargs "overrides:{'people': {'scenario': 'random'}}"
#   SoftArmHRCGain-v0 (configs/train/from_reward.yaml):
#     python -m rl_zoo3.train --algo ppo --env SoftArmHRCGain-v0 --gym-packages softarm_env -conf hyperparams/ppo.yml
#         --env-kwargs "overrides:{'reward': {'impulse_weight_per_ns': 60.0}}"
#   SoftArmHRCReach-v0 (configs/train/reach.yaml):
#     python -m rl_zoo3.train --algo ppo --env SoftArmHRCReach-v0 --gym-packages softarm_env -conf hyperparams/ppo.yml
SoftArmHRC-v0:
  n_envs: 1
  n_timesteps: 300000.0
  policy: MlpPolicy
  normalize: dict(norm_obs=True, norm_reward=True, gamma=0.9950124791926823, clip_obs=10.0)
  gamma: 0.9950124791926823
  n_steps: 1024
  batch_size: 64
  n_epochs: 10
  learning_rate: 0.0003
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  policy_kwargs: dict(net_arch=[64, 64], log_std_init=-1.0)
SoftArmHRCGain-v0:
  n_envs: 2
  n_timesteps: 120000.0
  policy: MlpPolicy
  normalize: dict(norm_obs=True, norm_reward=True, gamma=0.9753099120283326, clip_obs=10.0)
  gamma: 0.9753099120283326
  n_steps: 512
  batch_size: 256
  n_epochs: 10
  learning_rate: 0.0003
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  policy_kwargs: dict(net_arch=[64, 64], log_std_init=0.0)
SoftArmHRCReach-v0:
  n_envs: 1
  n_timesteps: 60000.0
  policy: MlpPolicy
  normalize: dict(norm_obs=True, norm_reward=True, gamma=0.9753099120283326, clip_obs=10.0)
  gamma: 0.9753099120283326
  n_steps: 1024
  batch_size: 64
  n_epochs: 10
  learning_rate: 0.0003
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  policy_kwargs: dict(net_arch=[64, 64], log_std_init=-1.0)
