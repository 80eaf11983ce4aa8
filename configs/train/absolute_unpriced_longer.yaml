# The control of the two-phase pilot (docs/benchmarks.md): absolute_unpriced.yaml's final model
# (302k control steps, 0.656 validation success) resumed with contact still not priced for 300k
# more (120k decisions in all), so that more steps alone can be told from the price's part.
# Pilot of 2026-12-25, pre-registered in docs/benchmarks.md; run as
#   python train.py --config configs/train/absolute_unpriced_longer.yaml --seed 0 \
#     --resume runs/absolute_unpriced_s0/final_model.zip --out runs/absolute_unpriced_longer_s0
base: absolute_unpriced.yaml
total_timesteps: 120000
