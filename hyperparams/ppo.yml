# RL Baselines3 Zoo hyperparameters for SoftArmHRC-v0 (the same PPO settings as
# configs/train/default.yaml; tests/test_train.py checks they agree):
#   pip install -e ".[zoo]"
#   python -m rl_zoo3.train --algo ppo --env SoftArmHRC-v0 --gym-packages softarm_env \
#       -conf hyperparams/ppo.yml --env-kwargs "config:{'people': {'scenario': 'random'}}"
SoftArmHRC-v0:
  n_envs: 2
  n_timesteps: !!float 1.5e5
  policy: 'MlpPolicy'
  n_steps: 2048
  batch_size: 256
  n_epochs: 5
  learning_rate: !!float 1e-4
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.1
  target_kl: 0.01
  ent_coef: 0.0
  policy_kwargs: "dict(net_arch=[64, 64], log_std_init=-1.5)"
