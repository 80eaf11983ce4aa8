# from_reward_lagrangian.yaml with a limit the policy can reach and a dual step a tenth as large:
# that pilot's limit (0.3 N s) sat below the baseline's mean episode impulse (0.49 N s on the
# 221-episode suite, 1.04 on the validation episodes) and its rollouts' impulse is heavy-tailed
# (mean 0.71, largest 17.3 N s), so the multiplier ratcheted up to 1,013 per N s and the success
# gain shrank to a third of the fixed weight's. Here the limit is the baseline's suite mean and
# a rollout mean of 17 N s moves the multiplier by 33, not 334. Pilot of 2026-12-24, pre-registered in docs/training.md.
base: from_reward_lagrangian.yaml
lagrangian:
  impulse_limit_ns: 0.5
  lr_per_ns: 2.0
  initial: 50.0
