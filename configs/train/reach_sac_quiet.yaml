# The benchmark's SAC row on SoftArmHRCReach-v0 (reach_sac.yaml) with the actor's noise starting
# at std exp(-1.5) = 0.22 before the tanh (sac.initial_log_std) instead of SB3's std about 1: the
# Reach rows' analysis (docs/benchmarks.md) found the exploration noise on the increments keeps
# the arm faster than success allows, so the success bonus is learned late. (The earlier
# default sac.log_std_init -1.5 meant this but never acted: SB3 reads it only with gSDE.)
# Pilot of 2026-12-24, pre-registered in docs/benchmarks.md.
base: reach_sac.yaml
sac:
  initial_log_std: -1.5
