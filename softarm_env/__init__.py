"""softarm-hrc: the UNIPI SoftArm with variable-stiffness joints as Gymnasium environments.

Importing the package registers ``SoftArmHRC-v0``.
"""

from gymnasium.envs.registration import register, registry

from .config import ConfigError, EnvConfig, load_config

__all__ = ["ConfigError", "EnvConfig", "load_config"]
__version__ = "0.1.0"

if "SoftArmHRC-v0" not in registry:
    register(
        id="SoftArmHRC-v0",
        entry_point="softarm_env.env:SoftArmHRCEnv",
        max_episode_steps=EnvConfig().max_episode_steps,
    )
