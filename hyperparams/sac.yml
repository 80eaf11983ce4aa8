# RL Baselines3 Zoo hyperparameters (sac) of the package's recipes, written by
# `python -m agents.training.zoo --write` from the training configs (tests check they agree):
#   pip install -e ".[zoo]"
#   SoftArmHRC-v0 (configs/train/residual.yaml):
#     python -m rl_zoo3.train --algo sac --env SoftArmHRC-v0 --gym-packages softarm_env -conf hyperparams/sac.yml
#         --env-kwargs "overrides:{'people': {'scenario': 'random'}}"
#   SoftArmHRCReach-v0 (configs/train/reach.yaml):
#     python -m rl_zoo3.train --algo sac --env SoftArmHRCReach-v0 --gym-packages softarm_env -conf hyperparams/sac.yml
#   SoftArmHRCGain-v0 (configs/train/from_reward_sac.yaml):
#     python -m rl_zoo3.train --algo sac --env SoftArmHRCGain-v0 --gym-packages softarm_env -conf hyperparams/sac.yml
#         --env-kwargs "overrides:{'reward': {'impulse_weight_per_ns': 60.0}}"
SoftArmHRC-v0:
  n_envs: 1
  n_timesteps: 300000.0
  policy: MlpPolicy
  normalize: dict(norm_obs=True, norm_reward=True, gamma=0.9950124791926823, clip_obs=10.0)
  gamma: 0.9950124791926823
  learning_rate: 0.0003
  buffer_size: 300000
  batch_size: 256
  learning_starts: 1000
  ent_coef: auto
  train_freq: 5
  gradient_steps: 1
  policy_kwargs: dict(net_arch=[256, 256])
SoftArmHRCReach-v0:
  n_envs: 1
  n_timesteps: 60000.0
  policy: MlpPolicy
  normalize: dict(norm_obs=True, norm_reward=True, gamma=0.9753099120283326, clip_obs=10.0)
  gamma: 0.9753099120283326
  learning_rate: 0.0003
  buffer_size: 300000
  batch_size: 256
  learning_starts: 1000
  ent_coef: auto
  policy_kwargs: dict(net_arch=[256, 256])
SoftArmHRCGain-v0:
  n_envs: 2
  n_timesteps: 120000.0
  policy: MlpPolicy
  normalize: dict(norm_obs=True, norm_reward=True, gamma=0.9753099120283326, clip_obs=10.0)
  gamma: 0.9753099120283326
  learning_rate: 0.0003
  buffer_size: 300000
  batch_size: 256
  learning_starts: 1000
  ent_coef: auto
  policy_kwargs: dict(net_arch=[256, 256])
