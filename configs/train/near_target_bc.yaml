# The shipped model's recipe (models/ppo_residual.zip is its seed 0's clone):
# gain_residual_bc.yaml with a teacher that also lets go of the
# C-force within 1 rad of the target, under the same seen-person clearance of 5 cm
# (escape:0.5:0:0.05:1.0; its fourth field is near_rad): a target in the grey area is then
# reached instead of escaped towards and pushed back from in turns. near_rad was chosen on the
# validation split over 0, 0.2, 0.3, 0.5 and 100 (docs/training.md, "Letting go near the
# target"). The training env also has controller.reflex_after_latch, which reflex_clone_v7's
# env added after training. python train.py --config configs/train/near_target_bc.yaml --seed 0
# --total-timesteps 2048 --out runs/near_s0, then runs/near_s0/warm_start_model.zip.
base: gain_residual_bc.yaml
env:
  controller: {reflex_after_latch: true}
warm_start:
  teacher: escape:0.5:0:0.05:1.0
