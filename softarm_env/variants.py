"""The registered variants of the env: each id is a named preset of the one env's config
(panda-gym's way: one env, tasks and action spaces as presets). A preset is merged onto the
config a user passes, under the user's overrides."""

from __future__ import annotations

from typing import Any

# where a learner meets the people: the progress slots and the seen-person distance (clipped
# at 0.3 m so that centimetres near a person stay resolved after normalisation)
_LEARNER_OBSERVATION = {"progress_memory": True, "seen_person_distance": True, "seen_person_distance_max_m": 0.3}
# where a learner sets the PD's target by increments: the target error, and what the increments
# still have to add (clipped at 0.1 rad so that the last centimetres stay resolved after
# normalisation; without the slot and the clip PPO's Reach policies stopped 0.05-0.17 rad short)
_JOINT_TARGET_OBSERVATION = {"target_error": True, "tracked_target_error": True, "tracked_target_error_max_rad": 0.1}

VARIANTS: dict[str, dict[str, Any]] = {
    # the residual on the C-force / CF-VST baseline, torque and stiffness commands at 100 Hz
    "SoftArmHRC-v0": {},
    # the sanity task: the same arm and reward, nobody present (the random distribution
    # draws only its "nobody" kind, so the suite's random episodes stay empty), no
    # perception; increments of the joint-position target the arm's PD tracks, a decision every
    # 5 control steps, the target error and the tracked target's error as slots
    "SoftArmHRCReach-v0": {
        "people": {"scenario": "random", "random": {"kind_weights": [0.0, 0.0, 0.0, 0.0, 1.0]}},
        "perception": {"enabled": False},
        "controller": {"action_mode": "absolute", "action_interface": "joint_delta", "decision_steps": 5},
        "observation": dict(_JOINT_TARGET_OBSERVATION),
    },
    # people of the random distribution, absolute joint-position increments: no baseline under the action
    "SoftArmHRCAbsolute-v0": {
        "people": {"scenario": "random"},
        "controller": {"action_mode": "absolute", "action_interface": "joint_delta", "decision_steps": 5},
        "observation": {**_LEARNER_OBSERVATION, **_JOINT_TARGET_OBSERVATION},
    },
    # people of the random distribution, one C-force gain residual shared by the joints at 20 Hz
    "SoftArmHRCGain-v0": {
        "people": {"scenario": "random"},
        "controller": {"action_interface": "shared_gain", "decision_steps": 5},
        "observation": _LEARNER_OBSERVATION,
    },
}
DEFAULT_ID = "SoftArmHRC-v0"


def preset(env_id: str) -> dict[str, Any]:
    """The config preset of a registered id (with or without the "softarm_env:" prefix)."""
    name = env_id.split(":", 1)[-1]
    if name not in VARIANTS:
        raise ValueError(f"env id {env_id!r} is not one of the registered variants {list(VARIANTS)}")
    return VARIANTS[name]
