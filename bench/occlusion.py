"""Recall and precision of the env's depth C-obstacle against pybullet's closest-point truth
for people placed where the arm hides them from a camera (tests/occlusion.py poses),
per camera alone and fused, with the env's own camera pipeline (noise, dropout); then
hands moving behind the arm through its shadow (0.5-2 m/s), the default pair of cameras,
with and without the reachability memory and the body model, recall at the frame's
capture time, at its delivery (capture + latency) and at the end of its use (the next
delivery).

    python bench/occlusion.py [--width 64 --height 48] [--dropout-fill neighbours|unknown]
                              [--static-only | --moving-only] [--speeds 0.5 1 2] [--coarse]
                              [--rules neither memory body both]
"""

from __future__ import annotations

import argparse
import sys
import warnings
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from occlusion import (  # noqa: E402
    MOVING_POSES,
    POSES,
    SMALL_POSES,
    Counts,
    camera_setups,
    make_env,
    measure,
    measure_moving,
)

RULES = {  # --rules picks by the first word
    "neither (the paper's)": {"memory": False, "body_model": False},
    "memory only": {"memory": True, "body_model": False},
    "body model only": {"memory": False, "body_model": True},
    "both (default)": {"memory": True, "body_model": True},
}
COARSE = {"grid_resolution_rad": [0.1745, 0.1745, 0.1745]}


def _add(total: Counts, c: Counts) -> None:
    total.true += c.true
    total.found += c.found
    total.claimed += c.claimed


def static(args) -> None:
    setups = camera_setups(args.width, args.height)
    extra = COARSE if args.coarse else {}
    envs = {name: make_env(cams, dropout_fill=args.dropout_fill, **extra) for name, cams in setups.items()}
    print(f"{'pose':>48} | " + " | ".join(f"{k:>14}" for k in setups) + "   (recall/precision)")
    for pose in SMALL_POSES + POSES:
        row = [measure(env, (pose,)) for env in envs.values()]
        print(f"{pose.name:>48} | " + " | ".join(f"{c.recall:>6.3f}/{c.precision:<7.3f}" for c in row), flush=True)
    row = [measure(env, POSES) for env in envs.values()]
    print(f"{'all body-part poses':>48} | " + " | ".join(f"{c.recall:>6.3f}/{c.precision:<7.3f}" for c in row))
    for env in envs.values():
        env.close()


def moving(args) -> None:
    cams = camera_setups(args.width, args.height)["both (fused)"]
    extra = COARSE if args.coarse else {}
    times = ("frame", "delivery", "end_of_use")
    print(f"\nmoving hands, both cameras; recall/precision at {' | '.join(times)}")
    for rules_name, rules in RULES.items():
        if rules_name.split()[0] not in args.rules:
            continue
        env = make_env(cams, dropout_fill=args.dropout_fill, **rules, **extra)
        totals = {t: Counts() for t in times}
        for speed in args.speeds:
            per_speed = {t: Counts() for t in times}
            for pose in MOVING_POSES:
                c = measure_moving(env, pose, speed, times=times)
                for t in times:
                    _add(per_speed[t], getattr(c, t))
                    _add(totals[t], getattr(c, t))
            cells = " | ".join(f"{per_speed[t].recall:.3f}/{per_speed[t].precision:.3f}" for t in times)
            print(f"{rules_name:>24} {speed:4.1f} m/s | {cells}", flush=True)
        frame, use = totals["frame"].recall, totals["delivery"].recall
        print(
            f"{rules_name:>24}   all    | "
            + " | ".join(f"{totals[t].recall:.3f}/{totals[t].precision:.3f}" for t in times)
            + f"   (delivery - frame recall: {use - frame:+.3f})",
            flush=True,
        )
        env.close()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--width", type=int, default=64)
    parser.add_argument("--height", type=int, default=48)
    parser.add_argument("--dropout-fill", default="neighbours")
    parser.add_argument("--static-only", action="store_true")
    parser.add_argument("--moving-only", action="store_true")
    parser.add_argument("--speeds", type=float, nargs="+", default=[0.5, 1.0, 2.0])
    parser.add_argument("--rules", nargs="+", default=["neither", "memory", "body", "both"], help="which rule settings")
    parser.add_argument("--coarse", action="store_true", help="a 10 degree grid (the tests'): the same rules, faster truth")
    args = parser.parse_args()
    warnings.simplefilter("ignore")
    if not args.moving_only:
        static(args)
    if not args.static_only:
        moving(args)
    print(f"reproduce: python {' '.join(sys.argv)}")


if __name__ == "__main__":
    main()
