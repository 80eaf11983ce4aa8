"""softarm-hrc: the UNIPI SoftArm with variable-stiffness joints as Gymnasium environments.

Importing the package registers ``SoftArmHRC-v0``. The env owns its time limit
(``task.time_limit_s``), so the registration adds no TimeLimit wrapper: raising the time
limit (or the control rate) alone gives the longer episode.
"""

from gymnasium.envs.registration import register, registry

from .config import ConfigError, EnvConfig, load_config

__all__ = ["ConfigError", "EnvConfig", "load_config"]
__version__ = "0.1.0"

if "SoftArmHRC-v0" not in registry:
    register(id="SoftArmHRC-v0", entry_point="softarm_env.env:SoftArmHRCEnv")
