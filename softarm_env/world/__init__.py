"""The world around the arm: people (body parts posed by scripted motions), the scenario
library (data), fixed bodies, and the geometric ground truth used by tests."""

from .motions import ScenarioConfig, load_scenario
from .people import People

__all__ = ["People", "ScenarioConfig", "load_scenario"]
