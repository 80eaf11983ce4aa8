"""Policies users run on the SoftArm environments: baselines with an SB3-style predict()."""

from .baselines import ArimotoPolicy, BaselinePolicy

__all__ = ["ArimotoPolicy", "BaselinePolicy"]
