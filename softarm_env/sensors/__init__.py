"""Sensors: the simulated depth cameras (rendered through the sim) and the sensing pipeline
that turns their frames into the C-obstacle and distance estimates the controllers read."""

from .camera import DepthCamera
from .pipeline import NO_PERCEPT, ObstacleCentres, Percept, SensingPipeline

__all__ = ["NO_PERCEPT", "DepthCamera", "ObstacleCentres", "Percept", "SensingPipeline"]
