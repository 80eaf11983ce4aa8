"""softarm-hrc: the UNIPI SoftArm with variable-stiffness joints as Gymnasium environments.

Importing the package registers ``SoftArmHRC-v0`` and its variants (``softarm_env.variants``:
``SoftArmHRCReach-v0``, ``SoftArmHRCAbsolute-v0``, ``SoftArmHRCGain-v0``), each a preset of the one env. The env owns its time limit
(``task.time_limit_s``), so the registration adds no TimeLimit wrapper: raising the time
limit (or the control rate) alone gives the longer episode.
"""

from gymnasium.envs.registration import register, registry

from .config import ConfigError, EnvConfig, load_config

__all__ = ["ConfigError", "EnvConfig", "load_config"]
__version__ = "0.1.0"

from .variants import VARIANTS

for _id in VARIANTS:
    if _id not in registry:
        register(id=_id, entry_point="softarm_env.env:SoftArmHRCEnv", kwargs={"variant": _id})
