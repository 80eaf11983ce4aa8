# gain_residual_bc.yaml (the shipped model's recipe) with a teacher that also lets go of the
# C-force within 1 rad of the target, under the same seen-person clearance of 5 cm
# (escape:0.5:0:0.05:1.0; its fourth field is near_rad): a target in the grey area is then
# reached instead of escaped towards and pushed back from in turns. near_rad was chosen on the
# validation split over 0, 0.2, 0.3, 0.5 and 100 (docs/training.md, "Letting go near the
# target"). The training env also has controller.reflex_after_latch, which the shipped model's
# env adds after training. Its clone, seed 0, is models/candidates/near_clone_v8.zip.
base: gain_residual_bc.yaml
env:
  controller: {reflex_after_latch: true}
warm_start:
  teacher: escape:0.5:0:0.05:1.0
