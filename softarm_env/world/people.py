"""People in the pybullet world: body parts as static primitive bodies, posed kinematically
by their scripted motions at every physics substep, with a soft contact per body part so
contacts with the arm give meaningful forces.

Each person follows their script on their own motion clock. It runs with the env's time
until the person touches the arm (`WithdrawalConfig`): then it stops (blocked, for the
reaction time), runs backwards (retreat), stands still (pause) and runs forwards again. Clock changes take effect at
control-step boundaries."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..config import BodyLayoutConfig, BodyPartConfig, DriveConfig, WithdrawalConfig
from ..sim import PhysicsClient, Primitive
from .generator import ScenarioGenerator
from .motions import MotionScript, PersonConfig, ScenarioConfig
from .pose_kernels import PART_ORDER, person_part_poses, quat_z_to_rows

SKIN_RGBA = (0.95, 0.75, 0.6, 1.0)
TABLE_RGBA = (0.5, 0.35, 0.2, 1.0)
PARKED_M = (0.0, 0.0, -10.0)  # where parts wait before their first pose (below the floor)
PARKED_DRIVEN_M = (10.0, 0.0, -10.0)  # driven parts wait away from the parked tables (they would touch)


def quat_z_to(direction: np.ndarray) -> np.ndarray:
    """Quaternions (..., 4) as (x, y, z, w) turning the local z axis onto `direction` (..., 3)."""
    d = np.asarray(direction, dtype=np.float64)
    return quat_z_to_rows(np.ascontiguousarray(d.reshape(-1, 3))).reshape(d.shape[:-1] + (4,))


NEAR_MARGIN_M = 0.1  # beyond the arm's reach by more than this, a part cannot touch it within a step


def part_extent_m(part: BodyPartConfig) -> float:
    """Radius (m) of a sphere around the part's centre that holds the whole part."""
    if part.shape == "capsule":
        return part.radius_m + 0.5 * part.length_m
    if part.shape == "sphere":
        return part.radius_m
    return float(np.linalg.norm(part.half_extents_m))


def part_primitive(part: BodyPartConfig) -> Primitive:
    return Primitive(part.shape, part.radius_m, part.length_m, tuple(part.half_extents_m))


@dataclass
class MotionClock:
    """A person's motion time tau(t) = tau0_s + rate * (t - t0_s), in s, and its scheduled
    changes [(env time s, new rate)] (rate +1 advancing, -1 retreating, 0 pausing)."""

    t0_s: float = 0.0
    tau0_s: float = 0.0
    rate: float = 1.0
    schedule: list[tuple[float, float]] = field(default_factory=list)

    def times(self, t_s: np.ndarray) -> np.ndarray:
        """Motion times (T,) for env times (T,); exactly t_s until the first change."""
        return self.tau0_s + self.rate * (t_s - self.t0_s)

    def advance_to(self, t_s: float) -> None:
        """Apply the scheduled changes due by env time t_s (at t_s)."""
        while self.schedule and self.schedule[0][0] <= t_s + 1e-12:
            _, rate = self.schedule.pop(0)
            self.tau0_s = float(self.times(np.array(t_s)))
            self.t0_s, self.rate = t_s, rate


@dataclass
class PartBody:
    body_id: int
    part: BodyPartConfig
    person: int


class People:
    """All people of a scenario, plus its fixed bodies.

    `source` is a fixed scenario, or a `ScenarioGenerator` that draws one per reset; then
    the bodies of its template (the largest scenario) are created once and the parts a
    drawn scenario does not use wait out of range (PARKED_M).
    """

    @classmethod
    def from_config(
        cls, sim: PhysicsClient, cfg, lateral_friction: float, arm_sphere: tuple[np.ndarray, float] | None = None
    ) -> People:
        """The people a PeopleConfig describes (its scenario, or its random distribution)."""
        from .generator import load_scenario  # the generator imports this module

        source = load_scenario(cfg.scenario, cfg.scenarios_file, cfg.random)
        return cls(sim, source, cfg.body_parts, cfg.layout, lateral_friction, cfg.withdrawal, arm_sphere, cfg.drive)

    def __init__(
        self,
        sim: PhysicsClient,
        source: ScenarioConfig | ScenarioGenerator,
        body_parts: tuple[BodyPartConfig, ...],
        layout: BodyLayoutConfig,
        lateral_friction: float,
        withdrawal: WithdrawalConfig = WithdrawalConfig(),
        arm_sphere: tuple[np.ndarray, float] | None = None,
        drive: DriveConfig = DriveConfig(),
    ) -> None:
        """arm_sphere: (centre (3,) m, radius m) holding everything of the arm that moves or
        can be touched; None poses every part at every substep. drive: kinematic parts, or
        bodies of their effective mass pulled onto their poses (`DriveConfig`)."""
        self.sim = sim
        self.driven = drive.mode == "force_limited"
        self._parked_m = PARKED_DRIVEN_M if self.driven else PARKED_M
        if self.driven:
            sim.set_constraint_erp(drive.constraint_erp)
        self.withdrawal = withdrawal
        self.arm_sphere = arm_sphere
        self.generator = source if isinstance(source, ScenarioGenerator) else None
        template = source.template if self.generator else source
        self.scenario = template
        self.kind = "fixed" if self.generator is None else "nobody"
        self.layout = layout
        self.part_cfg = {p.name: p for p in body_parts}
        self._bodies: dict[tuple[int, str], PartBody] = {}  # (person index, part name) -> body
        self.fixed_body_ids: list[int] = []
        for i, person in enumerate(template.people):
            for name in person.parts:
                part = self.part_cfg[name]
                shape = (part_primitive(part), self._parked_m, SKIN_RGBA)
                contact = (part.contact_stiffness_n_per_m, part.contact_damping_ns_per_m, lateral_friction)
                if self.driven:
                    mass = part.effective_mass_kg
                    body = sim.create_driven_body(*shape, *contact, mass, drive.max_force_n(mass, sim.gravity_m_per_s2))
                else:
                    body = sim.create_static_body(*shape, *contact)
                self._bodies[(i, name)] = PartBody(body, part, i)
        for fixed in template.fixed_bodies:
            box = Primitive("box", half_extents_m=tuple(fixed.half_extents_m))
            self.fixed_body_ids.append(
                sim.create_static_body(
                    box,
                    fixed.position_m,
                    TABLE_RGBA,
                    fixed.contact_stiffness_n_per_m,
                    fixed.contact_damping_ns_per_m,
                    lateral_friction,
                )
            )
        self._set_parts(list(self._bodies.values()))
        self.part_of_body = {p.body_id: p for p in self._bodies.values()}
        self.scripts: list[MotionScript] = []
        self.clocks: list[MotionClock] = []
        self.withdrawals = 0  # withdrawals started since reset
        self.moving = False
        self._plan: list[list[tuple[list[float], list[float]]]] = []

    def _set_parts(self, parts: list[PartBody]) -> None:
        """The parts in use, in scenario order, and their extents (P,) in m."""
        self.parts = parts
        self._extent_m = np.array([part_extent_m(p.part) for p in parts])

    @property
    def body_ids(self) -> list[int]:
        """Bodies of the parts in use (what the cameras see as people)."""
        return [p.body_id for p in self.parts]

    def _use(self, scenario: ScenarioConfig) -> None:
        """Map a drawn scenario onto the template's bodies; park what it does not use."""
        self.scenario = scenario
        self._set_parts([self._bodies[(i, name)] for i, person in enumerate(scenario.people) for name in person.parts])
        in_use = {p.body_id for p in self.parts}
        for part in self._bodies.values():
            if part.body_id not in in_use:
                self.sim.set_base_pose(part.body_id, list(self._parked_m), [0.0, 0.0, 0.0, 1.0])
        for k, body in enumerate(self.fixed_body_ids):
            placed = scenario.fixed_bodies[k].position_m if k < len(scenario.fixed_bodies) else PARKED_M
            self.sim.set_base_pose(body, list(placed), [0.0, 0.0, 0.0, 1.0])

    # ------------------------------------------------------------------ motion
    def reset(self, rng: np.random.Generator, arm_body: int | None = None, arm_points_m: np.ndarray | None = None) -> None:
        """New seeded motions (and a new scenario if drawn); people placed at their t = 0 pose.

        A drawn scenario whose people start within `start_clearance_m` of `arm_body` is
        drawn again (a person never starts inside or against the arm). `arm_points_m` (K, 3):
        points on the arm's path, which drawn hands aim at."""
        if self.generator is None:
            self._start(rng)
            return
        cfg = self.generator.cfg
        for _ in range(cfg.max_draws):
            self.kind, scenario = self.generator.sample(rng, arm_points_m)
            self._use(scenario)
            self._start(rng)
            if arm_body is None or self.clearance_m(arm_body, cfg.start_clearance_m) >= cfg.start_clearance_m:
                return
        raise RuntimeError(
            f"people.random: no scenario in {cfg.max_draws} draws (max_draws) starts "
            f"{cfg.start_clearance_m} m (start_clearance_m) clear of the arm; widen the distribution"
        )

    def clearance_m(self, arm_body: int, max_m: float) -> float:
        """Smallest distance (m) from the arm to a person's part or a fixed body, up to max_m."""
        bodies = self.body_ids + self.fixed_body_ids[: len(self.scenario.fixed_bodies)]
        return min((self.sim.closest_distance_m(arm_body, None, b, max_m) for b in bodies), default=max_m)

    def near(self, arm_body: int, margin_m: float) -> bool:
        """Whether a person's part or a fixed body is within margin_m of the arm (m)."""
        if not (self.parts or self.fixed_body_ids):
            return False
        return self.clearance_m(arm_body, margin_m) < margin_m

    def _start(self, rng: np.random.Generator) -> None:
        self.scripts = []
        for person in self.scenario.people:
            start = person.wrist_m if person.motion.moves == "hand" else person.shoulder_m
            self.scripts.append(MotionScript(person.motion, np.asarray(start, float), rng))
        self.clocks = [MotionClock() for _ in self.scripts]
        self.withdrawals = 0
        self.moving = any(s.moving for s in self.scripts)
        self.update(0.0)

    def feel(self, t_s: float, peak_force_by_body_n: dict[int, float]) -> None:
        """React to the contacts of the control step ending at env time t_s: the peak
        contact force (N) per body id over the step. Starts withdrawals and applies the
        clock changes due by t_s."""
        wd = self.withdrawal
        if wd.enabled and peak_force_by_body_n:
            for i, (script, clock) in enumerate(zip(self.scripts, self.clocks)):
                # only a person moving forward withdraws: one at rest (before the start, at
                # the end of the path, holding) or already going back does not
                if clock.rate != 1.0 or clock.schedule or not script.advancing(float(clock.times(np.array(t_s)))):
                    continue
                force = max((peak_force_by_body_n.get(p.body_id, 0.0) for p in self.parts if p.person == i), default=0.0)
                if force >= wd.trigger_force_n:  # blocked at once; pulls back after the reaction time
                    t_back = t_s + wd.reaction_delay_s
                    clock.schedule = [
                        (t_s, 0.0),
                        (t_back, -1.0),
                        (t_back + wd.retreat_s, 0.0),
                        (t_back + wd.retreat_s + wd.pause_s, 1.0),
                    ]
                    self.withdrawals += 1
        for clock in self.clocks:
            clock.advance_to(t_s)

    def plan(self, times_s: np.ndarray) -> None:
        """Poses of every part at each of the env times (T,) in s, for `apply`. A part that
        stays out of the arm's reach (`arm_sphere`, plus NEAR_MARGIN_M) at all T times cannot
        touch the arm in between: it is posed only at the last time (what the cameras see)."""
        if not self.parts:
            self._plan = [[] for _ in times_s]
            return
        poses = [
            self._person_poses(person, script.positions(clock.times(times_s)))
            for person, script, clock in zip(self.scenario.people, self.scripts, self.clocks)
        ]
        if len(poses) == 1:
            pos, quat = poses[0]
        else:
            pos = np.concatenate([p for p, _ in poses], axis=1)  # (T, P, 3)
            quat = np.concatenate([q for _, q in poses], axis=1)  # (T, P, 4)
        last = len(times_s) - 1
        if self.arm_sphere is None or self.driven:  # a driven part is pulled along at every substep
            near = [True] * len(self.parts)
        else:
            centre, radius = self.arm_sphere
            near = (np.linalg.norm(pos - centre, axis=2) - self._extent_m < radius + NEAR_MARGIN_M).any(axis=0).tolist()
        # per time step, per part: (position list, quaternion list), or None: not posed then
        pos_list, quat_list = pos.tolist(), quat.tolist()
        if all(near):
            self._plan = [list(zip(pk, qk)) for pk, qk in zip(pos_list, quat_list)]
            return
        self._plan = [
            [(p, q) if near_i or k == last else None for p, q, near_i in zip(pk, qk, near)]
            for k, (pk, qk) in enumerate(zip(pos_list, quat_list))
        ]

    def apply(self, k: int) -> None:
        """Move the parts to their planned pose k (those planned at k); driven parts are pulled
        there (all of them, at every substep: a part entering the arm's reach comes at its speed)."""
        move = self.sim.drive_pose if self.driven else self.sim.set_base_pose
        for part, pose in zip(self.parts, self._plan[k]):
            if pose is not None:
                move(part.body_id, *pose)

    def _person_poses(self, person: PersonConfig, point: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Positions (T, p, 3) and quaternions (T, p, 4) of the person's p parts, in
        person.parts order, for the moving point (the wrist or the shoulder) at T times (T, 3)."""
        point = np.ascontiguousarray(point, dtype=np.float64)
        if person.motion.moves == "hand":
            shoulder, wrist = np.repeat(np.asarray(person.shoulder_m, float)[None], len(point), axis=0), point
        else:  # the whole body moves with the shoulder
            shoulder, wrist = point, point + (np.asarray(person.wrist_m, float) - np.asarray(person.shoulder_m, float))
        cfg, lay = self.part_cfg, self.layout
        pos, quat = person_part_poses(
            shoulder,
            wrist,
            cfg["upper_arm"].length_m,
            cfg["forearm"].length_m,
            cfg["hand"].length_m + cfg["hand"].radius_m,
            lay.torso_below_shoulder_m,
            lay.torso_sideways_m,
            lay.torso_behind_shoulder_m,
            lay.head_above_torso_m,
        )
        index = [PART_ORDER.index(name) for name in person.parts]
        return pos[:, index], quat[:, index]

    def update(self, t_s: float) -> None:
        """Put every part at its pose for time t_s (driven parts at rest there)."""
        self.plan(np.array([t_s]))
        for part, pose in zip(self.parts, self._plan[0]):
            if pose is not None:
                self.sim.set_base_pose(part.body_id, *pose)
