"""The world around the arm: people (body parts posed by scripted motions), the scenario
library (data), fixed bodies, and the geometric ground truth used by tests."""

from .generator import ScenarioGenerator, load_scenario
from .motions import ScenarioConfig
from .people import People

__all__ = ["People", "ScenarioConfig", "ScenarioGenerator", "load_scenario"]
