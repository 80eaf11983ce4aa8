"""Speed and episodes of this checkout against an earlier git revision, in one process.

    python bench/compare_revisions.py --base bff5b2a [--steps 1500] [--repeats 3] [--episodes 8] [--clock cpu]

The base revision's `softarm_env` is exported (git archive) into a temporary folder under
another package name, and both envs run the "everything on" scene (two cameras, a person
between random waypoints) in turns, the median of the repeats kept: a speed-up measured in
one run, so machine noise hits both alike. Then `--episodes` episodes of the default random
scenario distribution (random actions, 300 steps, seeds 0, 1, ...) run under both: how many
are identical byte for byte, for how many steps each stays within the reference episodes'
tolerance (tests/reference_episodes.py: RTOL, ATOL), and the mean return of each revision
with the paired difference's 95 % interval. Speed work alone leaves episodes identical; a
change of behaviour (or another machine) shows as episodes that part after some steps, and
is judged on the statistics (docs/numerics.md).
"""

from __future__ import annotations

import argparse
import importlib
import subprocess
import sys
import tarfile
import tempfile
import warnings
from io import BytesIO
from pathlib import Path

import numpy as np
from steptimer import CLOCKS, timed_steps  # bench/, beside this script

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from reference_episodes import ATOL, RTOL  # noqa: E402  (the tolerance the reference episodes use)

ROOT = Path(__file__).resolve().parents[1]
SCENE = {"people": {"scenario": "random_waypoints"}}


def load_base(revision: str, folder: Path):
    """The base revision's env class, imported as package `softarm_base`."""
    archive = subprocess.run(
        ["git", "-C", str(ROOT), "archive", revision, "softarm_env"], check=True, capture_output=True
    ).stdout
    with tarfile.open(fileobj=BytesIO(archive)) as tar:
        if hasattr(tarfile, "data_filter"):  # Python >= 3.10.12 / 3.11.4
            tar.extractall(folder, filter="data")
        else:
            tar.extractall(folder)
    (folder / "softarm_env").rename(folder / "softarm_base")
    for path in (folder / "softarm_base").rglob("*.py"):  # absolute self-imports would load this checkout
        if any(line.lstrip().startswith(("from softarm_env", "import softarm_env")) for line in path.read_text().splitlines()):
            raise RuntimeError(f"{path.name} of {revision} imports softarm_env by name; cannot load it beside this checkout")
    sys.path.insert(0, str(folder))
    return importlib.import_module("softarm_base.env").SoftArmHRCEnv


def ms_per_step(env_class, steps: int, clock: str = "wall") -> float:
    env = env_class(config=SCENE)
    rng = np.random.default_rng(0)
    env.reset(seed=0)
    elapsed = timed_steps(env, rng.uniform(-1, 1, (steps, 6)).astype(np.float32), CLOCKS[clock])
    env.close()
    return elapsed / steps * 1e3


def episode(env_class, seed: int, steps: int = 300) -> tuple[np.ndarray, np.ndarray]:
    """Observations (steps + 1, obs size) and rewards (steps,) of one run (random seeded
    actions, reset after an episode's end)."""
    env = env_class()
    rng = np.random.default_rng(seed)
    obs, _ = env.reset(seed=seed)
    observations, rewards = [np.ravel(obs)], []
    for _ in range(steps):
        obs, reward, terminated, truncated, _ = env.step(rng.uniform(-1, 1, 6).astype(np.float32))
        if terminated or truncated:
            obs, _ = env.reset()
        observations.append(np.ravel(obs))
        rewards.append(reward)
    env.close()
    return np.array(observations, dtype=float), np.array(rewards, dtype=float)


def steps_within_tolerance(a: np.ndarray, b: np.ndarray) -> int:
    """How many leading rows of a and b (same shape) agree within RTOL / ATOL."""
    if a.shape != b.shape:
        return 0
    close = np.isclose(a, b, rtol=RTOL, atol=ATOL, equal_nan=True).all(axis=1)
    return int(np.argmin(close)) if not close.all() else len(close)


def compare_episodes(base_class, current_class, n: int) -> None:
    """Print how the two revisions' episodes of seeds 0 .. n-1 compare."""
    identical, within, returns = 0, [], []
    for seed in range(n):
        (obs_b, rew_b), (obs_c, rew_c) = episode(base_class, seed), episode(current_class, seed)
        identical += obs_b.tobytes() == obs_c.tobytes() and rew_b.tobytes() == rew_c.tobytes()
        within.append(steps_within_tolerance(obs_b, obs_c) if obs_b.shape == obs_c.shape else 0)
        returns.append((rew_b.sum(), rew_c.sum()))
    base_r, cur_r = np.array(returns).T
    diff = cur_r - base_r
    half = 1.96 * diff.std(ddof=1) / np.sqrt(n) if n > 1 else np.nan
    print(f"{n} episodes of the default distribution: {identical} identical byte for byte;")
    print(f"  observations within rtol {RTOL} / atol {ATOL} for {min(within)} steps at least (per seed: {within})")
    print(
        f"  mean return base {base_r.mean():.3f}, this checkout {cur_r.mean():.3f}, paired difference {diff.mean():+.3f} +- {half:.3f}"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--base", required=True, help="git revision to compare with (a commit, tag or branch)")
    parser.add_argument("--steps", type=int, default=1500)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--episodes", type=int, default=8)
    parser.add_argument(
        "--clock", choices=sorted(CLOCKS), default="wall", help="wall time, or this process's CPU time (a shared machine)"
    )
    args = parser.parse_args()
    if args.steps < 1 or args.repeats < 1 or args.episodes < 0:
        parser.error(f"--steps {args.steps} and --repeats {args.repeats} must be >= 1, --episodes {args.episodes} >= 0")
    warnings.simplefilter("ignore")
    from softarm_env.env import SoftArmHRCEnv as Current

    with tempfile.TemporaryDirectory() as tmp:
        try:
            Base = load_base(args.base, Path(tmp))
        except subprocess.CalledProcessError as exc:
            sys.exit(f"cannot export revision {args.base!r}: {exc.stderr.decode().strip()}")
        except RuntimeError as exc:
            sys.exit(str(exc))
        times = {"base": [], "current": []}
        ms_per_step(Base, 50), ms_per_step(Current, 50)  # warm-up: tables loaded, kernels compiled
        for _ in range(args.repeats):
            times["base"].append(ms_per_step(Base, args.steps, args.clock))
            times["current"].append(ms_per_step(Current, args.steps, args.clock))
        base, current = np.median(times["base"]), np.median(times["current"])
        print(f"{'revision':<24} {'ms/step':>8} {'steps/s':>8}")
        print(f"{args.base:<24} {base:>8.3f} {1e3 / base:>8.0f}")
        print(f"{'this checkout':<24} {current:>8.3f} {1e3 / current:>8.0f}")
        print(
            f"speed-up {base / current:.2f}x (median of {args.repeats}, {args.steps} steps each, everything on, "
            f"{args.clock} clock)"
        )
        if args.episodes:
            compare_episodes(Base, Current, args.episodes)
    print(f"reproduce: python {' '.join(sys.argv)}")


if __name__ == "__main__":
    main()
