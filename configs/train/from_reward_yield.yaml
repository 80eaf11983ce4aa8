# The default recipe (from_reward.yaml) with the contact reflex entry and no contact latch:
# a second action r, and for 0.3 s after each control step with contact the torque gains
# 1.0 * max(r, 0) times the felt external torque, so that the arm yields to what presses on
# it. Contact is felt by the momentum observer (no simulator contact forces in the inputs).
# Without the latch the learner keeps its push-on (from_reward_reflex.yaml's latch took it
# away) and can learn to yield while pushing on. Gain 1.0: the widest the env allows, which
# cut the teacher's mean impulse by 28 % against 0.3 (docs/training.md, "The reflex range").
# Pilot of 2026-12-24, pre-registered in docs/training.md.
base: from_reward.yaml
env:
  controller:
    residual_reflex_gain: 1.0
    reflex_hold_s: 0.3
    external_torque: observer
