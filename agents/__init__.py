"""Policies users run on the SoftArm environments: baselines with an SB3-style predict()."""

from .baselines import BaselinePolicy, arimoto_overrides, baseline_overrides

__all__ = ["BaselinePolicy", "arimoto_overrides", "baseline_overrides"]
