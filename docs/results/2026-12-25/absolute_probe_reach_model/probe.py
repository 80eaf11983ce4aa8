"""Run the Reach-trained PPO policy in the Absolute env, its observation mapped to Reach's layout."""
import sys, numpy as np
import softarm_env
from softarm_env.config import load_config
from softarm_env.env import SoftArmHRCEnv
from agents.policies.loading import load_policy
reach = "runs/reach_tracked_clip_s0"
rcfg = load_config(f"{reach}/env.yaml")
pol, rcfg = load_policy(f"{reach}/best_model.zip", rcfg)
renv = SoftArmHRCEnv(config=rcfg); renv.reset(seed=0)
acfg = load_config("runs/absolute_tracked_s0/env.yaml", {"observation": {"info_level": "full"}} if False else None)
mode = sys.argv[1] if len(sys.argv) > 1 else "people"
over = {"observation": {"info_level": "full"}}
if mode == "nobody":
    over = {"observation": {"info_level": "full"}, "people": {"random": {"kind_weights": [0.0, 0.0, 0.0, 0.0, 1.0]}}}
acfg = load_config(acfg, over)
env = SoftArmHRCEnv(config=acfg)
rs, as_ = renv.obs_slices, env.obs_slices
res = []
for seed in range(3000000, 3000000 + int(sys.argv[2] if len(sys.argv) > 2 else 20)):
    obs, _ = env.reset(seed=seed)
    done = False; t = 0; imp = 0.0
    while not done:
        o = np.zeros(renv.observation_space.shape, np.float32)
        for k, s in rs.items():
            o[s] = obs[as_[k]]
        o[rs["d_min_m"]] = 4.0; o[rs["cartesian_distance_m"]] = 4.0; o[rs["cforce_nm"]] = 0.0
        a = pol.predict(o, deterministic=True)[0]
        obs, r, term, trunc, info = env.step(a); t += 1
        imp += info.get("impulse_ns", 0.0)
        done = term or trunc
    res.append((info.get("is_success"), t, imp))
    print(seed, info.get("is_success"), t, round(imp, 3), flush=True)
print(mode, "success", np.mean([r[0] for r in res]), "impulse", np.mean([r[2] for r in res]))
