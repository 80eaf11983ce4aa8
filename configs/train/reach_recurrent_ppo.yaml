# The benchmark's RecurrentPPO row on SoftArmHRCReach-v0 (docs/benchmarks.md): the PPO row's
# recipe (reach.yaml, its `ppo` section: 1024 steps, batch 64, 10 epochs, lr 3e-4, log_std_init
# -1, 64x64) with sb3-contrib's LSTM policy (one layer of 256 units before the 64x64 heads).
# 60k decisions = 300k control steps. Pre-registered 2026-12-25.
base: reach.yaml
algo: recurrent_ppo
