"""How an episode ended: `classify_end` names the kind (one of END_KINDS: success, a physics
blow-up, the target occupied or in the grey area, a time limit with a person in the way or
while slow, a limit cycle, a local minimum) from the episode's joint path, recorded by the
per-step hook `PathRecorder`, and the env at its end. The headroom measurement classifies every
episode the baseline fails with it; the paper's Fig. 11 its stuck states.
"""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np

from softarm_env.world.ground_truth import arm_people_distance_m, people_geometry

GREY_NEIGHBOURHOOD = 0.9  # a stuck q whose neighbourhood cells are at least this occupied
NEIGHBOURHOOD_RAD = 0.2


class PathRecorder:
    """Per-step hook (agents.evaluation.episodes): the joint path (T + 1, 3) in rad of the episode
    and its last info."""

    def __init__(self) -> None:
        self.q: list[np.ndarray] = []
        self.last_info: dict = {}

    def __call__(self, env: gym.Env, obs, info: dict) -> None:
        if env.unwrapped.elapsed_steps == 0:
            self.q = []
        self.q.append(env.unwrapped.robot.q.copy())
        self.last_info = info

    @property
    def path_rad(self) -> np.ndarray:
        return np.array(self.q)


# How an episode ended, in the order `classify_end` tests them (README: Fig. 11, headroom)
END_KINDS = (
    "success",
    "physics blowup",
    "target occupied",  # a person's part within the perception margin of the arm at the target
    "target in the grey area",  # the target's cell in the C-obstacle with nobody there, or q's neighbourhood grey
    "time limit, person in the way",  # still getting closer; the straight path to the target crosses the C-obstacle
    "time limit, slow",  # still getting closer, nothing in the way
    "limit cycle",  # moving, but getting nowhere: C-obstacle cells near q come and go
    "local minimum",  # standing still short of the target: the repulsion balances the pull
)
PROGRESS_WINDOW_S = 2.0  # an episode still gained PROGRESS_RAD over its last this long: not stuck
PROGRESS_RAD = 0.05


def _path_blocked(grid, occupied: np.ndarray, q: np.ndarray, target: np.ndarray) -> bool:
    """Whether the straight joint-space segment from q to the target crosses an occupied cell."""
    n = int(np.ceil(np.linalg.norm(target - q) / float(np.min(grid.step_rad)))) + 1
    cells = {grid.nearest_cell(q + s * (target - q)) for s in np.linspace(0.0, 1.0, n + 1)}
    return bool(occupied[list(cells)].any())


def classify_end(env: gym.Env, path_rad: np.ndarray, success: bool, end: str = "") -> dict:
    """What ended an episode (one of END_KINDS) from its joint path and the env at its
    end (before the next reset), with the facts the kind rests on."""
    base = env.unwrapped
    target = base.task.target_rad
    facts = {"kind": "success", "grey_fraction": math.nan, "target_clearance_m": math.nan}
    if success:
        return facts
    if end == "physics_blowup":
        return {**facts, "kind": "physics blowup"}
    q = path_rad[-1]
    last = path_rad[-max(int(PROGRESS_WINDOW_S / base.dt), 1) :]
    grid, occupied = base.perception.grid, base.perception.cobstacle.full_map()
    cells = grid.neighbourhood(q, NEIGHBOURHOOD_RAD)
    grey = float(occupied[cells].mean()) if len(cells) else 0.0
    people = people_geometry(base.sim, {b: p.part for b, p in base.people.part_of_body.items()}, base.people.body_ids)
    clearance = float(arm_people_distance_m(base.robot.kinematics, target, people, np.inf)[0])
    facts = {**facts, "grey_fraction": grey, "target_clearance_m": clearance}
    if clearance <= base.config.perception.margin_m:
        return {**facts, "kind": "target occupied"}
    if occupied[grid.nearest_cell(target)] or grey >= GREY_NEIGHBOURHOOD:
        return {**facts, "kind": "target in the grey area"}
    if np.linalg.norm(last[0] - target) - np.linalg.norm(last[-1] - target) >= PROGRESS_RAD:
        blocked = _path_blocked(grid, occupied, q, target)
        return {**facts, "kind": "time limit, person in the way" if blocked else "time limit, slow"}
    return {**facts, "kind": "limit cycle" if np.ptp(last, axis=0).max() > 0.05 else "local minimum"}
