# SoftArmHRCAbsolute-v0 in two phases: absolute_unpriced.yaml's model at 300k control steps
# (contact not priced; 0.64 validation success), resumed under the variant's own reward (absolute.yaml:
# 10 per N s) for 300k more (120k decisions in all). Does the price refine a policy that already
# reaches, or undo it? Pilot of 2026-12-25, pre-registered in docs/benchmarks.md; run as
#   python train.py --config configs/train/absolute_priced_after_unpriced.yaml --seed 0 \
#     --resume runs/absolute_unpriced_s0/final_model.zip --out runs/absolute_priced_after_unpriced_s0
base: absolute.yaml
total_timesteps: 120000
