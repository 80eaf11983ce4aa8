# Issue 31's off-policy recipe: SAC from the teacher's data, in the shipped model's env and with
# its teacher (near_target_bc.yaml: escape:0.5:0:0.05:1.0, the reflex entry, the latch keeping
# it). The teacher's 30k transitions go into the replay buffer, its actions are cloned into the
# actor, and the critic takes 20k updates on them with the actor held (agents/training/warm_start.py);
# then SAC learns from the env's reward with contact priced at 60 per N s (the from-reward
# recipe's price), the actor's noise starting small (log-std -3: std 0.05 before the tanh),
# the entropy coefficient learned from 0.01, a third of SAC's usual learning rate. The clone is
# checked at step 0 and stays a candidate in model selection. Pre-registered in docs/training.md.
base: near_target_bc.yaml
algo: sac
total_timesteps: 150000
checkpoint_freq_steps: 25000
env:
  controller: {external_torque: observer}   # the shipped model's env: contact felt by the momentum observer
  reward: {impulse_weight_per_ns: 60.0}
warm_start:
  dagger_rounds: 0
  critic_steps: 20000
sac:
  learning_rate: 0.0001
  gamma: 0.995               # the PPO fine-tunes' (a 2 s horizon at 100 Hz)
  buffer_size: 300000
  batch_size: 256
  learning_starts: 0
  ent_coef: auto_0.01
  initial_log_std: -3.0
  net_arch: [64, 64]
