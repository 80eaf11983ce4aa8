# RL Baselines3 Zoo hyperparameters (tqc) of the package's recipes, written by
# `python -m agents.training.zoo --write` from the training configs (tests check they agree):
#   pip install -e ".[zoo]"
#   SoftArmHRC-v0 (configs/train/residual.yaml):
#     python -m rl_zoo3.train --algo tqc --env SoftArmHRC-v0 --gym-packages softarm_env -conf hyperparams/tqc.yml
#         --env-kwargs "overrides:{'people': {'scenario': 'random'}}"
#   SoftArmHRCReach-v0 (configs/train/reach.yaml):
#     python -m rl_zoo3.train --algo tqc --env SoftArmHRCReach-v0 --gym-packages softarm_env -conf hyperparams/tqc.yml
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
  top_quantiles_to_drop_per_net: 2
  policy_kwargs: dict(net_arch=[256, 256], n_quantiles=25, n_critics=2)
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
  top_quantiles_to_drop_per_net: 2
  policy_kwargs: dict(net_arch=[256, 256], n_quantiles=25, n_critics=2)
