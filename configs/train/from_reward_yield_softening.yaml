# The reflex entry without the latch (from_reward_yield.yaml) with the stiffness back in the
# action, as a law it modulates: action_interface "shared_gain_softening", the shared C-force
# gain, then an exponent b that scales the CF-VST law's softening by 4^b on every joint (b = 0
# the law; b = 1 four times as deep, down to the arm's minimum), then the reflex entry. The law
# softens only where the C-force is, near people, so the entry's noise leaves tracking and
# settling alone elsewhere (a raw stiffness residual under wide noise spoiled them: a pilot of
# the team's, docs/training.md, 0.79 -> 0.85 training success against 0.92 without it). A soft arm
# presses on a person with less force for the same deflection, so a learner that pushes on can
# push on softly. Pilot of 2026-12-24, pre-registered in docs/training.md.
base: from_reward_yield.yaml
env:
  controller:
    action_interface: shared_gain_softening
