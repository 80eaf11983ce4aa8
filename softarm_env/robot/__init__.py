"""The SoftArm: kinematic model, antagonistic VSA joints, URDF, and the pybullet body with
its physics substep loop."""

from .kinematics import MOVING_CAPSULES, MOVING_LINK_INDICES, ArmKinematics, Capsules
from .robot import ArmBody, SoftArmRobot
from .vsa import Allocation, VSABank

__all__ = [
    "MOVING_CAPSULES",
    "MOVING_LINK_INDICES",
    "Allocation",
    "ArmBody",
    "ArmKinematics",
    "Capsules",
    "SoftArmRobot",
    "VSABank",
]
