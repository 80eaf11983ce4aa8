# SoftArmHRCAbsolute-v0 priced after it reaches, gently: the unpriced 600k recipe's model
# (absolute_unpriced_longer.yaml; seed 0: 0.950 held-out, contact not priced) resumed under the
# variant's own reward (the env's default 10 per N s, which absolute.yaml keeps) for 300k control
# steps more (180k decisions in all), at a third of the learning rate and with each update's KL
# limited, so the price refines the reach rather than unlearning it. A resume takes this config's
# algorithm settings. Pilot of 2026-12-25, pre-registered in docs/benchmarks.md; run as
#   python train.py --config configs/train/absolute_priced_finetune.yaml --seed 0 \
#     --resume runs/absolute_unpriced_longer_s0/best_model.zip --out runs/absolute_priced_finetune_s0
base: absolute.yaml
total_timesteps: 180000
ppo:
  learning_rate: 0.0001
  target_kl: 0.02
