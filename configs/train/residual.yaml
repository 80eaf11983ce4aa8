# SoftArmHRC-v0 from the reward alone: the benchmark's standard PPO (the Reach recipe, reach.yaml;
# `algo` picks the section) on the residual on the C-force / CF-VST baseline's torque and
# stiffness commands at 100 Hz (a decision every control step), people of the random distribution,
# validation on the named scenarios too. 300k decisions = 300k control steps, the Reach and
# Absolute rows' budget; checks every 50k.
base: reach.yaml
env_id: SoftArmHRC-v0
total_timesteps: 300000
env:
  people: {scenario: random}
eval_freq_steps: 50000
eval_per_named: 3
checkpoint_freq_steps: 50000
# SAC and TQC (`algo: sac` / `tqc`; reach.yaml's sections): an update every 5 decisions, the 20 Hz
# variants' number of updates per control step (one per decision at 100 Hz, 300k updates, would
# take about 1.6 h of updates alone on one core here: 19 ms per update of the 256x256 networks)
sac: &off_policy
  train_freq: 5
tqc: *off_policy
