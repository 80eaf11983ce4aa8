# SoftArmHRCAbsolute-v0 in two phases: absolute_unpriced.yaml's final model (contact not priced;
# 302k control steps, 0.656 validation success), resumed under the variant's own reward (the env's
# default 10 per N s, which absolute.yaml keeps) for 300k more (120k decisions in all). Does the
# price refine a policy that already reaches, or undo it? Without --resume this config trains
# 600k control steps priced from scratch. Pilot of 2026-12-25, pre-registered in
# docs/benchmarks.md; run as
#   python train.py --config configs/train/absolute_priced_after_unpriced.yaml --seed 0 \
#     --resume runs/absolute_unpriced_s0/final_model.zip --out runs/absolute_priced_after_unpriced_s0
base: absolute.yaml
total_timesteps: 120000
