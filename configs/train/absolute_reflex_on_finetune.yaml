# absolute_reflex_finetune.yaml with the reflex entry starting on: its mean at r = 1 (the other
# entries as the 604k model's), so that the run starts where the "reflex held on" probe was and
# PPO learns where to keep yielding and where not. Pilot of 2026-12-25, pre-registered in
# docs/benchmarks.md; run as
#   python train.py --config configs/train/absolute_reflex_on_finetune.yaml --seed 0 \
#     --init-from runs/absolute_unpriced_longer_s0/final_model.zip --out runs/absolute_reflex_on_finetune_s0
base: absolute_reflex_finetune.yaml
warm_start:
  new_entry_mean: 1.0
