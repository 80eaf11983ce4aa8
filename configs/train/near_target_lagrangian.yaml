# Issue 31's constrained recipe: the shipped model's (near_target_bc.yaml: the clone of
# escape:0.5:0:0.05:1.0 with two DAgger rounds, in the shipped model's env with the momentum
# observer), then PPO fine-tunes the clone with the impulse as a constraint (a Lagrange
# multiplier by dual ascent toward 0.6 N s per training episode, about 0.7 of the teacher's
# level on this distribution, on top of the env's 10 per N s) on episodes drawn where the rule
# touches people: hand approaches 60 % of the random scenarios (the teacher's impulse is almost
# all there: docs/training.md, "Where the teacher's impulse is"). Larger PPO steps than the
# earlier fine-tunes (lr 3e-4, KL limit 0.02), which kept the clone where it was.
# Pre-registered in docs/training.md.
base: near_target_bc.yaml
total_timesteps: 200000
env:
  controller: {external_torque: observer}
  people:
    random: {kind_weights: [0.6, 0.1, 0.1, 0.1, 0.1]}
lagrangian:
  impulse_limit_ns: 0.6
  lr_per_ns: 5.0
  initial: 10.0
ppo:
  learning_rate: 0.0003
  target_kl: 0.02
