# SoftArmHRCAbsolute-v0 from the reward alone with TQC: absolute.yaml (people of the random
# distribution, perception on, joint-target increments at 20 Hz, validation on the named
# scenarios too) with algo tqc (reach.yaml's tqc section, the Reach benchmark's TQC row).
# 60k decisions = 300k control steps.
base: absolute.yaml
algo: tqc
