# The benchmark's SAC row on SoftArmHRC-v0: residual.yaml with algo sac and the actor's noise
# starting at std 0.22 before the tanh, as the Reach row's (reach_sac_quiet.yaml)
base: residual.yaml
algo: sac
sac:
  initial_log_std: -1.5
