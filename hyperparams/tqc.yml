# RL Baselines3 Zoo hyperparameters (tqc) of the package's recipes, written by
# `python -m agents.training.zoo --write` from the training configs (tests check they agree):
#   pip install -e ".[zoo]"
#   SoftArmHRCReach-v0 (configs/train/reach.yaml):
#     python -m rl_zoo3.train --algo tqc --env SoftArmHRCReach-v0 --gym-packages softarm_env -conf hyperparams/tqc.yml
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
