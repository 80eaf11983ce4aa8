# The benchmark's TQC row on SoftArmHRCReach-v0: reach.yaml with algo tqc (its tqc section)
base: reach.yaml
algo: tqc
