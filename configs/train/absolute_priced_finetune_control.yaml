# The control of the gentle priced fine-tune (docs/benchmarks.md): the same resume of the unpriced
# 600k model under the variant's own reward for 300k control steps, at the recipe's own learning
# rate (3e-4) and without a KL limit, so that the learning rate's part can be told. Pilot of
# 2026-12-25, pre-registered in docs/benchmarks.md; run as
#   python train.py --config configs/train/absolute_priced_finetune_control.yaml --seed 0 \
#     --resume runs/absolute_unpriced_longer_s0/final_model.zip --out runs/absolute_priced_finetune_control_s0
base: absolute_priced_finetune.yaml
ppo:
  learning_rate: 0.0003
  target_kl: null
