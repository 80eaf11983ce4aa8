# Training config of `python train.py` (keys: agents/training/config.py TrainConfig): the best
# recipe found from the reward alone, configs/train/from_reward.yaml (no teacher, no cloned
# actions; docs/training.md "From the reward alone"). Other named recipes beside this file:
# additive_residual.yaml (the earlier default), near_target_bc.yaml (the clone of the
# hand-written rule: models/ppo_residual.zip), reach.yaml (the sanity task).
base: from_reward.yaml
