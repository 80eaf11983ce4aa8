"""Recall and precision of the env's depth C-obstacle against pybullet's closest-point truth
for people placed where the arm hides them from a camera (tests/occlusion.py poses),
per camera alone and fused, with the env's own camera pipeline (noise, dropout).

    python bench/occlusion.py [--width 64 --height 48] [--dropout-fill neighbours|unknown]
"""

from __future__ import annotations

import argparse
import sys
import warnings
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from occlusion import POSES, SMALL_POSES, camera_setups, make_env, measure  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--width", type=int, default=64)
    parser.add_argument("--height", type=int, default=48)
    parser.add_argument("--dropout-fill", default="neighbours")
    args = parser.parse_args()
    warnings.simplefilter("ignore")
    setups = camera_setups(args.width, args.height)
    envs = {name: make_env(cams, dropout_fill=args.dropout_fill) for name, cams in setups.items()}
    print(f"{'pose':>48} | " + " | ".join(f"{k:>14}" for k in setups) + "   (recall/precision)")
    for pose in SMALL_POSES + POSES:
        row = [measure(env, (pose,)) for env in envs.values()]
        print(f"{pose.name:>48} | " + " | ".join(f"{c.recall:>6.3f}/{c.precision:<7.3f}" for c in row), flush=True)
    row = [measure(env, POSES) for env in envs.values()]
    print(f"{'all body-part poses':>48} | " + " | ".join(f"{c.recall:>6.3f}/{c.precision:<7.3f}" for c in row))
    for env in envs.values():
        env.close()
    print(f"reproduce: python {' '.join(sys.argv)}")


if __name__ == "__main__":
    main()
