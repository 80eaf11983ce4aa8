# SoftArmHRCAbsolute-v0 from the reward alone (people of the random distribution, perception on,
# increments of the joint-position target at 20 Hz, no baseline under the action): the Reach
# recipe (reach.yaml; `algo` picks the section) with validation on the named scenarios too.
# 60k decisions = 300k control steps.
base: reach.yaml
env_id: SoftArmHRCAbsolute-v0
eval_per_named: 3
