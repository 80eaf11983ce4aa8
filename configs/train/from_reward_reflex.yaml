# The default recipe (from_reward.yaml) with the arm's own ways of being gentle in contact
# given to the learner and to the env: the contact reflex entry (a second action: the
# torque gains 0.3 max(r, 0) times the felt external torque for 0.3 s after a contact, so
# the arm yields), the contact latch (0.3 s in contact: the baseline's command, the reflex
# kept), and contact felt by the momentum observer (no simulator contact forces in the
# inputs). Pilot of 2026-12-24, pre-registered in docs/training.md.
base: from_reward.yaml
env:
  controller:
    residual_reflex_gain: 0.3
    reflex_hold_s: 0.3
    contact_latch_s: 0.3
    reflex_after_latch: true
    external_torque: observer
