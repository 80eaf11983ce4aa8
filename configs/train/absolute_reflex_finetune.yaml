# SoftArmHRCAbsolute-v0 with the contact reflex entry: a 4th action r, and for 0.3 s after each
# control step with contact the PD's torque gains 0.5 * max(r, 0) times the felt external torque,
# so that the arm yields to what presses on it (the residual variants' reflex entry; contact felt
# by the momentum observer, no simulator contact forces). A new run from a seed's unpriced 600k
# model's networks (--init-from: the three increments as that model's, r at mean 0, its noise
# exp(0) = 1), then absolute_priced_finetune.yaml's 300k control steps on the variant's own reward.
# Pilot of 2026-12-25, pre-registered in docs/benchmarks.md; run as
#   python train.py --config configs/train/absolute_reflex_finetune.yaml --seed 0 \
#     --init-from runs/absolute_unpriced_longer_s0/final_model.zip --out runs/absolute_reflex_finetune_s0
base: absolute_priced_finetune.yaml
total_timesteps: 60000     # decisions = 300k control steps, counted from 0 (a new run)
env:
  controller:
    residual_reflex_gain: 0.5  # at 1.0 the arm strikes a clamped hand again and again at 20 Hz (0.5 settles)
    reflex_hold_s: 0.3
    external_torque: observer
ppo:
  log_std_init: 0.0        # the new entry's starting noise; the increments keep the model's
