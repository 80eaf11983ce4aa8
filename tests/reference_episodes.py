"""Short reference episodes: the same seeds and actions replayed after a change must give
the recorded episode within a tolerance (tests/test_structure.py).

    python tests/reference_episodes.py            # compare this checkout with the recording
    python tests/reference_episodes.py --write    # re-record (only when a change of behaviour
                                                  # is intended; say so in the commit)

Why a tolerance and short episodes: on one machine the same seed gives the same episode bit
for bit (tests/test_determinism.py), but another CPU's BLAS rounds the last bits of numpy's
matrix products differently (1e-16 relative). Such differences stay tiny over tens of
steps; over hundreds a discrete decision (a C-obstacle cell in or out, a contact made or
not) can flip and the episodes part. So each case is a few tens of steps, chosen to hold
its event (a C-force, a contact), and compared with RTOL / ATOL.

Only the public API is used (gym.make, reset, step), so the recording does not depend on
the env's insides.
"""

from __future__ import annotations

import argparse
import hashlib
import platform
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np

import softarm_env  # noqa: F401

PATH = Path(__file__).resolve().parent / "data" / "reference_episodes.npz"
# the tolerance of a comparison with a recording made on another machine: values in SI
# units (rad, rad/s, N, N*m, N*s, m) and a reward of order 1
RTOL, ATOL = 1e-6, 1e-9
INFO_KEYS = ("impulse_ns", "peak_contact_force_n", "cforce_nm", "final_action", "d_min_m", "cartesian_distance_m")
# name -> (config, seed, steps, action kind)
CASES = {
    "default_random": ({}, 3, 40, "random"),
    "moving_person_two_cameras_random": ({"people": {"scenario": "random_waypoints"}}, 9, 40, "random"),
    "moving_person_baseline": ({"people": {"scenario": "reach_and_retreat"}}, 2, 40, "zero"),
    "fast_hand_contact_baseline": (  # the hand hits the arm at step 52
        {
            "people": {"scenario": "hand_approach_fast"},
            "task": {"start_rad": [0.0, 0.3, 0.0], "target_rad": [0.0, 0.3, 0.0], "terminate_on_success": False},
        },
        0,
        60,
        "zero",
    ),
    "clamp_on_table_baseline": (  # the arm meets the hand on the table at step 14
        {
            "people": {"scenario": "hand_clamp"},
            "task": {"start_rad": [0.0, 0.6, 0.0], "target_rad": [0.0, -0.2, 0.0], "terminate_on_success": False},
        },
        0,
        60,
        "zero",
    ),
}


def record(name: str) -> dict[str, np.ndarray]:
    """The case's observations, rewards, flags and INFO_KEYS, each as '<name>/<key>'."""
    return run(name, *CASES[name])


def run(name: str, config: dict, seed: int, steps: int, kind: str) -> dict[str, np.ndarray]:
    """An episode of `steps` steps from reset(seed) with random (seeded) or zero actions, as
    record gives it."""
    env = gym.make("SoftArmHRC-v0", config=config)
    rng = np.random.default_rng(seed)
    obs, _ = env.reset(seed=seed)
    rows = {"obs": [obs], "reward": [], "done": []}
    rows.update({k: [] for k in INFO_KEYS})
    for _ in range(steps):
        action = (rng.uniform(-1, 1, size=6) if kind == "random" else np.zeros(6)).astype(np.float32)
        obs, reward, terminated, truncated, info = env.step(action)
        rows["obs"].append(obs)
        rows["reward"].append(reward)
        rows["done"].append([terminated, truncated])
        for k in INFO_KEYS:
            rows[k].append(np.asarray(info[k], dtype=np.float64))
        if terminated or truncated:
            obs, _ = env.reset()
            rows["obs"].append(obs)
    env.close()
    return {f"{name}/{k}": np.asarray(v) for k, v in rows.items()}


def digest(data: dict[str, np.ndarray]) -> str:
    """SHA-256 of the arrays' names, dtypes, shapes and bytes (signs of zero and NaN
    payloads included)."""
    h = hashlib.sha256()
    for key in sorted(data):
        value = np.ascontiguousarray(data[key])
        h.update(f"{key}|{value.dtype.str}|{value.shape}|".encode())
        h.update(value.tobytes())
    return h.hexdigest()


def record_all() -> dict[str, np.ndarray]:
    out: dict[str, np.ndarray] = {}
    for name in CASES:
        out.update(record(name))
    return out


def differences(data: dict[str, np.ndarray], reference: dict[str, np.ndarray]) -> dict[str, float]:
    """Per key, the largest |a - b| / (ATOL + RTOL |b|) (<= 1: within tolerance; inf: the
    shapes or the NaN / inf pattern differ)."""
    out = {}
    for key, value in data.items():
        ref = reference[key]
        if value.shape != ref.shape or not np.array_equal(np.isfinite(value), np.isfinite(ref)):
            out[key] = np.inf
            continue
        finite = np.isfinite(ref)
        if not np.array_equal(value[~finite], ref[~finite], equal_nan=True):
            out[key] = np.inf
            continue
        a, b = value[finite].astype(float), ref[finite].astype(float)
        out[key] = float(np.max(np.abs(a - b) / (ATOL + RTOL * np.abs(b)), initial=0.0))
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--write", action="store_true", help=f"re-record {PATH.name}")
    parser.add_argument("--path", type=Path, default=PATH, help="the recording to write or compare with")
    args = parser.parse_args()
    data = record_all()
    if args.write:
        args.path.parent.mkdir(parents=True, exist_ok=True)
        meta = f"numpy {np.__version__}, {platform.machine()}, Python {platform.python_version()}"
        np.savez_compressed(args.path, recorded_with=np.array(meta), **data)
        print(f"wrote {args.path} ({args.path.stat().st_size} bytes; {meta})")
        return
    with np.load(args.path) as ref:
        worst = differences(data, {k: ref[k] for k in data})
    bad = {k: v for k, v in worst.items() if v > 1.0}
    print(f"largest difference: {max(worst.values()):.3g} of the tolerance (rtol {RTOL}, atol {ATOL})")
    print("within tolerance" if not bad else f"beyond tolerance: {bad}")
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
