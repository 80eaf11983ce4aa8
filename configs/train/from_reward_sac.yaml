# The from-reward recipe (from_reward.yaml: SoftArmHRCGain-v0, one shared C-force gain, a
# decision every 5 control steps, a 2 s horizon, impulse priced at 60 per N s, 600k control
# steps, 2 envs) learned by SAC instead of PPO: the benchmark's SAC row on the Gain variant.
# SAC's settings are the Reach row's (reach.yaml); the actor starts with SAC's own wide noise
# (action std about 1 before the tanh), as wide as PPO needed here (log_std_init 0).
base: from_reward.yaml
algo: sac
sac:
  learning_rate: 0.0003
  buffer_size: 300000
  batch_size: 256
  learning_starts: 1000
  net_arch: [256, 256]
