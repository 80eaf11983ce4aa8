"""Controllers: pure numpy, never pybullet or gymnasium; inputs are joint state and models."""

from .arimoto import ArimotoController

__all__ = ["ArimotoController"]
