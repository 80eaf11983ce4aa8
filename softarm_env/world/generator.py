"""A distribution of people scenarios, as data: one scenario drawn per episode.

`people.scenario: random` draws, at every reset, one of these kinds (weights in
`people.random.kind_weights`):
- `hand_approach`: a hand and forearm come towards a point (on the arm's path this episode,
  with probability `aim_at_arm_probability`, else in the `reach_box`) from any side
  (azimuth uniform over 360 degrees) and stop there;
- `pass_through`: a whole person walks past the arm on a straight line at a random
  distance;
- `reach_and_retreat`: a whole person standing at the edge of the workspace reaches towards
  such a point, holds, and pulls back;
- `clamp_on_table`: a hand lies on a table near the arm, where the arm can press it;
- `nobody`.
Speeds are uniform in `speed_m_per_s` (0.1-2 m/s by default), start delays and hold times in
their ranges, points near the arm uniform in the `reach_box`. The bodies of the largest
scenario (one whole person and a table) exist all the time; parts a scenario does not use
wait out of every camera's range.
"""

from __future__ import annotations

from collections.abc import Mapping
from importlib import resources
from typing import Any

import numpy as np
import yaml

from ..config import ConfigError, RandomPeopleConfig, read_yaml, validate
from ..names import SCENARIO_KINDS as KINDS
from .motions import FixedBodyConfig, MotionConfig, PersonConfig, ScenarioConfig

WHOLE_PERSON = ("hand", "forearm", "upper_arm", "head", "torso")
TABLE = FixedBodyConfig(position_m=(0.45, 0.0, 0.1), half_extents_m=(0.12, 0.2, 0.1))


def template() -> ScenarioConfig:
    """The largest scenario: the bodies created once per env."""
    return ScenarioConfig(people=(PersonConfig(parts=WHOLE_PERSON),), fixed_bodies=(TABLE,))


class ScenarioGenerator:
    """Draws a ScenarioConfig per episode from a RandomPeopleConfig."""

    def __init__(self, cfg: RandomPeopleConfig) -> None:
        self.cfg = cfg
        w = np.asarray(cfg.kind_weights, float)
        self.weights = w / w.sum()
        self._aim: np.ndarray | None = None
        self.template = template()

    def sample(self, rng: np.random.Generator, arm_points_m: np.ndarray | None = None) -> tuple[str, ScenarioConfig]:
        """A kind and its scenario; `arm_points_m` (K, 3): points on the arm's path this
        episode, which hands aim at (with probability aim_at_arm_probability)."""
        self._aim = None if arm_points_m is None or len(arm_points_m) == 0 else np.asarray(arm_points_m, float)
        kind = KINDS[int(rng.choice(len(KINDS), p=self.weights))]
        return kind, getattr(self, f"_{kind}")(rng)

    # ------------------------------------------------------------------ kinds
    def _u(self, rng: np.random.Generator, pair: tuple[float, float]) -> float:
        return float(rng.uniform(*pair))

    def _point(self, rng: np.random.Generator) -> np.ndarray:
        """Where a hand goes: near a point of the arm's path, or anywhere in the reach box."""
        if self._aim is not None and rng.uniform() < self.cfg.aim_at_arm_probability:
            offset = rng.normal(size=3)
            offset *= self.cfg.aim_offset_m * rng.uniform() ** (1 / 3) / max(np.linalg.norm(offset), 1e-12)
            point = self._aim[int(rng.integers(len(self._aim)))] + offset
            point[2] = max(point[2], self.cfg.reach_box_low_m[2])  # never below the box's floor
            return point
        return rng.uniform(self.cfg.reach_box_low_m, self.cfg.reach_box_high_m)

    def _hand_approach(self, rng):
        target = self._point(rng)
        away = _horizontal(rng.uniform(0.0, 2 * np.pi))
        wrist = target + self._u(rng, self.cfg.approach_distance_m) * away
        shoulder = wrist + 0.45 * away + np.array([0.0, 0.0, 0.1])
        motion = MotionConfig(
            kind="approach",
            moves="body",
            end_m=_t(shoulder + (target - wrist)),
            speed_m_per_s=self._u(rng, self.cfg.speed_m_per_s),
            start_delay_s=self._u(rng, self.cfg.start_delay_s),
        )
        return ScenarioConfig(
            people=(PersonConfig(parts=("hand", "forearm"), shoulder_m=_t(shoulder), wrist_m=_t(wrist), motion=motion),)
        )

    def _pass_through(self, rng):
        heading = rng.uniform(0.0, 2 * np.pi)
        direction, normal = _horizontal(heading), _horizontal(heading + np.pi / 2)
        closest = self._u(rng, self.cfg.pass_distance_m) * normal
        z = self._u(rng, self.cfg.shoulder_height_m)
        start = closest - 1.5 * direction + np.array([0.0, 0.0, z])
        wrist = start - 0.25 * normal + np.array([0.0, 0.0, -0.45])  # arm hanging towards the workspace
        motion = MotionConfig(
            kind="pass_through",
            moves="body",
            end_m=_t(start + 3.0 * direction),
            speed_m_per_s=self._u(rng, self.cfg.speed_m_per_s),
            start_delay_s=self._u(rng, self.cfg.start_delay_s),
        )
        return ScenarioConfig(
            people=(PersonConfig(parts=WHOLE_PERSON, shoulder_m=_t(start), wrist_m=_t(wrist), motion=motion),)
        )

    def _reach_and_retreat(self, rng):
        away = _horizontal(rng.uniform(0.0, 2 * np.pi))
        shoulder = self._u(rng, self.cfg.stand_distance_m) * away + np.array(
            [0.0, 0.0, self._u(rng, self.cfg.shoulder_height_m)]
        )
        wrist = shoulder - 0.2 * away + np.array([0.0, 0.0, -0.35])
        motion = MotionConfig(
            kind="reach_and_retreat",
            moves="hand",
            end_m=_t(self._point(rng)),
            speed_m_per_s=self._u(rng, self.cfg.speed_m_per_s),
            start_delay_s=self._u(rng, self.cfg.start_delay_s),
            hold_s=self._u(rng, self.cfg.hold_s),
        )
        return ScenarioConfig(
            people=(PersonConfig(parts=WHOLE_PERSON, shoulder_m=_t(shoulder), wrist_m=_t(wrist), motion=motion),)
        )

    def _clamp_on_table(self, rng):
        top = TABLE.position_m[2] + TABLE.half_extents_m[2]
        spot = np.array(TABLE.position_m) + rng.uniform(-1, 1, 3) * np.array([0.08, 0.12, 0.0])
        wrist = np.array([spot[0], spot[1], top + 0.04])
        away = _horizontal(rng.uniform(0.0, 2 * np.pi))
        shoulder = wrist + np.array([0.54 * away[0], 0.54 * away[1], 0.0])
        return ScenarioConfig(
            people=(
                PersonConfig(parts=("hand",), shoulder_m=_t(shoulder), wrist_m=_t(wrist), motion=MotionConfig(kind="static")),
            ),
            fixed_bodies=(TABLE,),
        )

    def _nobody(self, rng):
        return ScenarioConfig()


def _horizontal(angle: float) -> np.ndarray:
    return np.array([np.cos(angle), np.sin(angle), 0.0])


def _t(v: np.ndarray) -> tuple[float, float, float]:
    return (float(v[0]), float(v[1]), float(v[2]))


def load_scenario(name: str, scenarios_file: str = "", random_cfg: RandomPeopleConfig | None = None):
    """The named scenario from the built-in library or from `scenarios_file`; "random" is
    a ScenarioGenerator over `random_cfg`."""
    if name == "random":
        return ScenarioGenerator(random_cfg or RandomPeopleConfig())
    if scenarios_file:
        library: Any = read_yaml(scenarios_file, "people.scenarios_file")
        where = f"{scenarios_file!r}"
    else:
        text = resources.files("softarm_env.world").joinpath("scenarios.yaml").read_text(encoding="utf-8")
        library, where = yaml.safe_load(text), "the built-in scenario library"
    library = library or {}
    if not isinstance(library, Mapping):
        raise ConfigError(f"scenario file {where} must hold a mapping of scenario names")
    if name not in library:
        raise ConfigError(f"people.scenario = {name!r} is not in {where}; known: {sorted(library)} or 'random'")
    return validate(ScenarioConfig, library[name] or {}, where=f"scenario {name!r} in {where}")
