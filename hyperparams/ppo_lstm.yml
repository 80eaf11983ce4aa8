# RL Baselines3 Zoo hyperparameters (ppo_lstm) of the package's recipes, written by
# `python -m agents.training.zoo --write` from the training configs (tests check they agree):
#   pip install -e ".[zoo]"
#   SoftArmHRCReach-v0 (configs/train/reach_recurrent_ppo.yaml):
#     python -m rl_zoo3.train --algo ppo_lstm --env SoftArmHRCReach-v0 --gym-packages softarm_env -conf hyperparams/ppo_lstm.yml
SoftArmHRCReach-v0:
  n_envs: 1
  n_timesteps: 60000.0
  policy: MlpLstmPolicy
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
