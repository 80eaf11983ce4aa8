# The from-reward recipe with the impulse as a constraint instead of a heavier fixed weight:
# the env's default impulse weight (10 per N s) plus a Lagrange multiplier raised by dual
# ascent while the training episodes' mean impulse exceeds 0.3 N s (the baseline's level on
# the training distribution is about 0.5 N s). Started at 50 (about the fixed recipe's 60).
base: from_reward.yaml
env:
  observation: {info_level: minimal}
  reward: {impulse_weight_per_ns: 10.0}
lagrangian:
  impulse_limit_ns: 0.3
  lr_per_ns: 20.0
  initial: 50.0
