# The gentle priced fine-tune continued with more of the episodes where it presses on people: the
# random distribution's hand approaches drawn twice as often (kind weights 0.6, 0.1, 0.1, 0.15,
# 0.05 for hand_approach, pass_through, reach_and_retreat, clamp_on_table, nobody; the variant's:
# 0.3, 0.25, 0.25, 0.1, 0.1), 300k control steps more from absolute_priced_finetune.yaml's final
# model (240k decisions in all). Validation draws from this distribution too; the held-out suite
# runs on the variant's own (--env-config runs/absolute_priced_finetune_s0/env.yaml). Pilot of 2026-12-25, pre-registered in docs/benchmarks.md; run as
#   python train.py --config configs/train/absolute_priced_finetune_hands.yaml --seed 0 \
#     --resume runs/absolute_priced_finetune_s0/final_model.zip --out runs/absolute_priced_finetune_hands_s0
base: absolute_priced_finetune.yaml
total_timesteps: 240000
env:
  people: {random: {kind_weights: [0.6, 0.1, 0.1, 0.15, 0.05]}}
