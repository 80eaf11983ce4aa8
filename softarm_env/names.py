"""Every enumeration and count of the package, defined once.

`Literal` types are the source; `get_args(T)` gives their values where a tuple is needed
(CLI choices, dispatch-table checks), so a name is never spelled in two lists.
"""

from __future__ import annotations

from typing import Literal, get_args

N_JOINTS = 3  # the SoftArm: base yaw, shoulder pitch, elbow pitch
N_ACTIONS = 2 * N_JOINTS  # per joint a torque and a stiffness command

JointAxis = Literal["yaw", "pitch"]
ActionMode = Literal["absolute", "residual"]
# what the residual's torque entries act on: added to the torque command, or the gain of the
# C-force inside it (controller.residual_torque)
ResidualTorque = Literal["additive", "cforce_gain"]
# what an action's entries are (controller.action_interface): "command", the actuators'
# torque and stiffness commands; "shared_gain", one C-force gain for every joint (residual
# only); "shared_gain_softening", that gain and one exponent of the stiffness law's softening
# (residual only); "joint_position", joint-position targets the arm's PD tracks; "joint_delta",
# increments of that target per decision
ActionInterface = Literal["command", "shared_gain", "shared_gain_softening", "joint_position", "joint_delta"]
# the interfaces whose first entry is one C-force gain for every joint (residual only)
SHARED_GAIN_INTERFACES = ("shared_gain", "shared_gain_softening")
# the interfaces whose action sets the target the arm's PD tracks
JOINT_INTERFACES = ("joint_position", "joint_delta")
CForceVariant = Literal["none", "static", "md", "pd", "cog"]
StiffnessPolicy = Literal["max", "min", "v_vst", "cf_vst", "combined"]
# Named stiffness set-ups of the paper's Table I (plus the combined law): see control.stiffness.PRESETS
StiffnessPreset = Literal["max", "min", "v_vst", "cf_vsta", "cf_vstb", "combined"]
CostKind = Literal["limit_exceeded", "limit_ratio"]
ForceLimitKind = Literal["transient", "quasi_static"]
BodyPartName = Literal["hand", "forearm", "upper_arm", "head", "torso"]
BodyPartShape = Literal["capsule", "sphere", "box"]
MotionKind = Literal["static", "approach", "pass_through", "reach_and_retreat", "random_waypoints"]
MotionMover = Literal["hand", "body"]  # the wrist moves (elbow by IK), or the whole person
TruncationReason = Literal["time_limit", "physics_blowup"]
# the kinds of people scenario `people.scenario: random` draws (world/generator.py)
SCENARIO_KINDS = ("hand_approach", "pass_through", "reach_and_retreat", "clamp_on_table", "nobody")
# the risk CF-VST reads: the paper's |F_R|, or (ours) the C-force magnitude without the
# cancellation of opposite cells, which stays high deep inside the C-obstacle
RiskMeasure = Literal["unsigned_cforce", "cforce"]
# what a dropped-out depth pixel means: the smallest valid neighbour, or an unknown ray
DropoutFill = Literal["neighbours", "unknown"]

CFORCE_VARIANTS: tuple[str, ...] = get_args(CForceVariant)
STIFFNESS_POLICIES: tuple[str, ...] = get_args(StiffnessPolicy)
STIFFNESS_PRESETS: tuple[str, ...] = get_args(StiffnessPreset)
BODY_PART_NAMES: tuple[str, ...] = get_args(BodyPartName)
ACTION_MODES: tuple[str, ...] = get_args(ActionMode)
ACTION_INTERFACES: tuple[str, ...] = get_args(ActionInterface)
