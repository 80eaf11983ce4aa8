"""Run the Reach-trained PPO policy in the Absolute env, its observation mapped to Reach's layout.

python probe.py nobody 10    # or: python probe.py people 20
"""

import sys

import numpy as np

from agents.policies.loading import load_policy
from softarm_env.config import load_config
from softarm_env.env import SoftArmHRCEnv

REACH = "runs/reach_tracked_clip_s0"
ABSOLUTE = "runs/absolute_tracked_s0"
NOBODY = {"people": {"random": {"kind_weights": [0.0, 0.0, 0.0, 0.0, 1.0]}}}

mode = sys.argv[1] if len(sys.argv) > 1 else "people"
episodes = int(sys.argv[2]) if len(sys.argv) > 2 else 20
policy, reach_cfg = load_policy(f"{REACH}/best_model.zip", load_config(f"{REACH}/env.yaml"))
reach_env = SoftArmHRCEnv(config=reach_cfg)
overrides = {"observation": {"info_level": "full"}, **(NOBODY if mode == "nobody" else {})}
env = SoftArmHRCEnv(config=load_config(load_config(f"{ABSOLUTE}/env.yaml"), overrides))
reach_slots, slots = reach_env.obs_slices, env.obs_slices
results = []
for seed in range(3_000_000, 3_000_000 + episodes):
    obs, _ = env.reset(seed=seed)
    done, steps, impulse = False, 0, 0.0
    while not done:
        mapped = np.zeros(reach_env.observation_space.shape, np.float32)
        for name, where in reach_slots.items():
            mapped[where] = obs[slots[name]]
        mapped[reach_slots["d_min_m"]] = 4.0  # what Reach reads with nobody present
        mapped[reach_slots["cartesian_distance_m"]] = 4.0
        mapped[reach_slots["cforce_nm"]] = 0.0
        action = policy.predict(mapped, deterministic=True)[0]
        obs, _, terminated, truncated, info = env.step(action)
        steps, impulse = steps + 1, impulse + info["impulse_ns"]
        done = terminated or truncated
    results.append((info["is_success"], impulse))
    print(seed, info["is_success"], steps, round(impulse, 3), flush=True)
print(mode, "success", np.mean([r[0] for r in results]), "impulse", np.mean([r[1] for r in results]))
