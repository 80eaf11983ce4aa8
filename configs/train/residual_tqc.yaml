# The benchmark's TQC row on SoftArmHRC-v0: residual.yaml with algo tqc (SB3's starting noise, as
# the Reach row's reach_tqc.yaml)
base: residual.yaml
algo: tqc
