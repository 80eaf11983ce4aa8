# The reflex entry without the latch (from_reward_yield.yaml) with the stiffness back in the
# action: action_interface "shared_gain_stiffness", the shared C-force gain, then one
# stiffness residual for every joint (the stiffness command base + 1.0 * b: b = -1 takes it half
# the VSA's range below the CF-VST law's), then the reflex entry. A soft arm presses on a
# person with less force for the same deflection, so the learner that pushes on can push on
# softly. Pilot of 2026-12-24, pre-registered in docs/training.md.
base: from_reward_yield.yaml
env:
  controller:
    action_interface: shared_gain_stiffness
    residual_scale: 1.0
