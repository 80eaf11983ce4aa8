# The benchmark's SAC row on SoftArmHRCReach-v0: reach.yaml with algo sac (its sac section)
base: reach.yaml
algo: sac
