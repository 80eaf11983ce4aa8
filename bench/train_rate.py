"""SB3 PPO training steps per second on SoftArmHRC-v0 with a person in the scene, with 1 env
and with 2 envs in a SubprocVecEnv, next to panda-gym's PandaReach-v3 under the same PPO
settings when panda-gym is installed. Noisy machine: compare the ratios within one run.

    python bench/train_rate.py [--steps 8192] [--rounds 4] [--torch-threads N] [--info-level minimal|full]

The two envs learn in turns, --rounds chunks each (whole 1024-step rollouts), so a busy
spell of a shared machine slows both alike; the ratio is that of their total times, with
the range of the per-round ratios.

--torch-threads sets torch's intra-op threads in the learner process (default: the training
CLI's rule, agents/policies/cores.py: with SubprocVecEnv workers the cores they leave free, at least
1; with one env one per core). torch's own choice, one thread per core, makes the learner
spin against its SubprocVecEnv workers: on 2 cores 2 envs ran 1.2-1.7x slower.
--info-level is SoftArmHRC-v0's observation.info_level (default minimal: the keys training reads, fewer to pickle across
SubprocVecEnv's pipes).
"""

from __future__ import annotations

import argparse
import sys
import time
import warnings
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # the checkout's agents/
from agents.policies.cores import threads_beside, usable_cores  # noqa: E402


def make_model(env_id: str, n_envs: int, env_kwargs: dict | None = None):
    """A PPO model on n_envs copies of env_id (SubprocVecEnv for more than one), warmed up:
    workers started, tables loaded, one rollout and update done."""
    from gymnasium import spaces
    from stable_baselines3 import PPO
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

    vec = make_vec_env(
        env_id, n_envs=n_envs, seed=0, env_kwargs=env_kwargs, vec_env_cls=SubprocVecEnv if n_envs > 1 else DummyVecEnv
    )
    policy = "MultiInputPolicy" if isinstance(vec.observation_space, spaces.Dict) else "MlpPolicy"  # PandaReach: Dict
    model = PPO(policy, vec, n_steps=1024 // n_envs, batch_size=256, n_epochs=10, device="cpu", seed=0)
    model.learn(1024)
    return model


def rates_in_turns(models: list, steps: int, rounds: int) -> tuple[list[float], list[float]]:
    """PPO steps/s of each model over `steps` steps, learnt in `rounds` chunks taken in turns
    (a busy spell of a shared machine slows all alike); and the per-round ratios of the
    first model's rate to the second's."""

    totals, ratios = [0.0] * len(models), []
    chunk = max(1024, steps // rounds // 1024 * 1024)  # whole rollouts of 1024 steps
    for _ in range(rounds):
        times = []
        for i, model in enumerate(models):
            t0 = time.perf_counter()
            model.learn(chunk, reset_num_timesteps=False)
            times.append(time.perf_counter() - t0)
            totals[i] += times[-1]
        if len(times) > 1:
            ratios.append(times[1] / times[0])
    return [chunk * rounds / t for t in totals], ratios


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--steps", type=int, default=8192)
    parser.add_argument("--rounds", type=int, default=4)
    parser.add_argument("--torch-threads", type=int, default=None)
    parser.add_argument("--info-level", choices=("minimal", "full"), default="minimal")
    args = parser.parse_args()
    if args.steps < 1024 or args.rounds < 1 or (args.torch_threads is not None and args.torch_threads < 1):
        parser.error(f"--steps {args.steps} (>= 1024), --rounds {args.rounds} and --torch-threads must be >= 1")
    warnings.simplefilter("ignore")
    import torch

    person = {"config": {"people": {"scenario": "random"}, "observation": {"info_level": args.info_level}}}
    try:
        import panda_gym  # noqa: F401
    except ImportError:
        panda_gym = None
    rows = []
    for n in (1, 2):
        torch.set_num_threads(args.torch_threads or (threads_beside(n) if n > 1 else usable_cores()))
        models = [make_model("softarm_env:SoftArmHRC-v0", n, person)]
        if panda_gym is not None:
            models.append(make_model("panda_gym:PandaReach-v3", n))
        rates, ratios = rates_in_turns(models, args.steps, args.rounds)
        for m in models:
            m.get_env().close()
        envs = f"{n} env{'s' if n > 1 else ''}, {torch.get_num_threads()} learner thread(s)"
        rows.append((f"SoftArmHRC-v0, random people, {envs}", rates[0], None))
        if panda_gym is not None:
            rows.append((f"PandaReach-v3, {envs}", rates[1], (rates[0] / rates[1], min(ratios), max(ratios))))
    print(f"{'configuration':<56} {'PPO steps/s':>12} {'SoftArm / Panda':>18}")
    for name, r, ratio in rows:
        tail = "" if ratio is None else f"{ratio[0]:>6.2f} ({ratio[1]:.2f}-{ratio[2]:.2f})"
        print(f"{name:<56} {r:>12.0f} {tail:>18}")
    soft = [r for name, r, _ in rows if name.startswith("SoftArm")]
    print(f"SoftArmHRC-v0 2 envs / 1 env: {soft[1] / soft[0]:.2f}; the ratios timed in {args.rounds} turns (per-turn range)")
    print(f"reproduce: python {' '.join(sys.argv)}")


if __name__ == "__main__":
    main()
