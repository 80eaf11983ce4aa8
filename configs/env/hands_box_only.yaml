# The training distribution with hands that never aim at the arm's path (only at the reach
# box): python -m agents.suite --policy baseline --env-config configs/env/hands_box_only.yaml
people:
  scenario: random
  random: {aim_at_arm_probability: 0.0}
