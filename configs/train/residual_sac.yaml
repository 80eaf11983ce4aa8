# The benchmark's SAC row on SoftArmHRC-v0: residual.yaml with algo sac and the actor's noise
# starting at std 0.22 before the tanh, as the Reach row's (reach_sac_quiet.yaml)
base: residual.yaml
algo: sac
sac:
  initial_log_std: -1.5
# (hyperparams/sac.yml's SoftArmHRC-v0 entry is residual.yaml's SAC with SB3's starting noise: RL Zoo
# has no setting for the actor's starting log-std, as for the Reach rows)
