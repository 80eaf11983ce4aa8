# The reflex entry without the latch (from_reward_yield.yaml) with what the arm feels in the
# observation: the momentum observer's external joint torque, clipped at 10 N*m
# (observation.felt_torque). Without it a learner cannot tell pressing on a person from being
# stuck: 73 % of SAC's impulse on the suite is delivered while a touched person holds still
# against the arm (docs/benchmarks.md, "Where the impulse is").
# Pilot of 2026-12-25, pre-registered in docs/training.md.
base: from_reward_yield.yaml
env:
  observation: {felt_torque: true}
