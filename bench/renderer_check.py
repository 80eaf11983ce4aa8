"""The analytic depth camera against pybullet's TinyRenderer over many random scenes: per
pixel, the class of the first surface (nothing / person / arm / other) and the z-depth.

    python bench/renderer_check.py [--scenes 40] [--width 64 --height 48]

Each scene is a reset of SoftArmHRC-v0 with `people.scenario: random` (a drawn scenario,
the arm at a random start) and 0-150 steps of the baseline; both default cameras render
it with each renderer, with the floor (as a depth-image observation sees it) and without
(as the C-obstacle pipeline renders). Silhouette pixels (a 3x3 neighbour shows another body in
either render, or another primitive of the analytic scene) are reported apart: there TinyRenderer's
tessellated meshes and the exact surfaces may disagree by a pixel.
"""

from __future__ import annotations

import argparse
import contextlib
import sys
import time

import gymnasium as gym
import numpy as np

import softarm_env  # noqa: F401
from softarm_env.sensors.analytic import silhouette_edges
from softarm_env.sensors.camera import DepthCamera

NONE, PERSON, ARM, OTHER = 0, 1, 2, 3
CLASS_NAMES = ("nothing", "person", "arm", "other")


def classes(seg: np.ndarray, people: list[int], arm_id: int) -> np.ndarray:
    """Class (H, W) of each pixel's first surface."""
    out = np.full(seg.shape, OTHER)
    out[seg < 0] = NONE
    out[np.isin(seg, people)] = PERSON
    out[seg == arm_id] = ARM
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--scenes", type=int, default=40)
    parser.add_argument("--width", type=int, default=64)
    parser.add_argument("--height", type=int, default=48)
    args = parser.parse_args()
    cams = [
        {"width_px": args.width, "height_px": args.height},
        {"position_m": [1.2, 1.5, 1.3], "width_px": args.width, "height_px": args.height},
    ]
    env = gym.make("SoftArmHRC-v0", config={"people": {"scenario": "random"}, "perception": {"cameras": cams}})
    base = env.unwrapped
    kin, arm_id = base.robot.kinematics, base.robot.body.body_id
    pairs = [
        (DepthCamera(base.sim, c, "tiny_renderer"), DepthCamera(base.sim, c, "analytic", kin))
        for c in base.config.perception.cameras
    ]
    rng = np.random.default_rng(0)
    n_pix = {"all": 0, "interior": 0}
    agree = {"all": 0, "interior": 0}
    confusion = np.zeros((4, 4), dtype=np.int64)
    diffs: dict[int, list[np.ndarray]] = {PERSON: [], ARM: [], OTHER: []}
    seconds = {"tiny_renderer": 0.0, "analytic": 0.0}
    renders = 0
    for scene in range(args.scenes):
        env.reset(seed=scene)
        for _ in range(int(rng.integers(0, 150))):
            *_, terminated, truncated, _ = env.step(np.zeros(env.action_space.shape))
            if terminated or truncated:
                break
        people, q = base.people.body_ids, base.robot.q
        for floor in (True, False):
            with contextlib.nullcontext() if floor else base.sim.floor_hidden():
                for tiny, ana in pairs:
                    t0 = time.perf_counter()
                    d_t, s_t = tiny.render()
                    t1 = time.perf_counter()
                    d_a, s_a = ana.render(arm_id, q)
                    seconds["tiny_renderer"] += t1 - t0
                    seconds["analytic"] += time.perf_counter() - t1
                    renders += 1
                    c_t, c_a = classes(s_t, people, arm_id), classes(s_a, people, arm_id)
                    kinds, _, centres, frames, dims = ana.scene_primitives(arm_id, q)
                    _, primitive = ana._analytic.render(kinds, np.arange(len(kinds)), centres, frames, dims)
                    interior = ~silhouette_edges([s_t, s_a, primitive])
                    for key, mask in (("all", np.ones_like(interior)), ("interior", interior)):
                        n_pix[key] += int(mask.sum())
                        agree[key] += int((mask & (c_t == c_a)).sum())
                    np.add.at(confusion, (c_t[interior], c_a[interior]), 1)
                    both = interior & (c_t == c_a) & np.isfinite(d_t) & np.isfinite(d_a)
                    for cls, found in diffs.items():
                        where = both & (c_t == cls)
                        found.append(d_a[where] - d_t[where])
    env.close()
    by_class = {CLASS_NAMES[k]: np.abs(np.concatenate(v)) for k, v in diffs.items()}
    print(f"{args.scenes} scenes x 2 cameras x floor on/off = {renders} frame pairs at {args.width}x{args.height}")
    print(
        f"class agreement: all pixels {agree['all'] / n_pix['all']:.4f}, off silhouettes {agree['interior'] / n_pix['interior']:.4f}"
    )
    print(f"silhouette pixels: {1 - n_pix['interior'] / n_pix['all']:.3f} of all")
    print("confusion off silhouettes (rows TinyRenderer, columns analytic):")
    print(f"{'':>10}" + "".join(f"{n:>10}" for n in CLASS_NAMES))
    for i, name in enumerate(CLASS_NAMES):
        print(f"{name:>10}" + "".join(f"{v:>10d}" for v in confusion[i]))
    for label, d in (("every surface", np.concatenate(list(by_class.values()))), *by_class.items()):
        if d.size:
            q = np.percentile(d, [50, 90, 99, 99.9]) * 1e3
            print(
                f"|depth difference| off silhouettes, {label} ({d.size} px): median {q[0]:.2f} mm, 90 % {q[1]:.2f}, "
                f"99 % {q[2]:.2f}, 99.9 % {q[3]:.2f}, max {d.max() * 1e3:.2f} mm; within 1 cm {np.mean(d <= 0.01):.4f}, "
                f"2 cm {np.mean(d <= 0.02):.4f}"
            )
    print(
        f"render time per frame: TinyRenderer {seconds['tiny_renderer'] / renders * 1e3:.3f} ms, "
        f"analytic {seconds['analytic'] / renders * 1e3:.3f} ms (ratio {seconds['tiny_renderer'] / seconds['analytic']:.1f}x)"
    )
    print(f"reproduce: python {' '.join(sys.argv)}")


if __name__ == "__main__":
    main()
