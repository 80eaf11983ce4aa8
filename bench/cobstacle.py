"""C-obstacle timing: full map, neighbourhood query and the geometric ground truth.

    python bench/cobstacle.py [--repeats 20]

For the default grid and 64x48 and 160x120 frames: table build time and size, then per
frame the full C-obstacle map, a neighbourhood query (membership and d_min of every cell
near q, on a fresh frame: no memo), the env's per-step query (membership near q's cell, fresh
frame) and the pybullet closest-point check of the same cells, with ratios; then the time to
build the default config's tables. One core (numpy single-threaded by default here).
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np

from softarm_env.config import EnvConfig, replace
from softarm_env.perception import CObstacleMap, CSpaceGrid
from softarm_env.perception.depth_table import build_table, inflation_m
from softarm_env.robot import ArmBody, ArmKinematics
from softarm_env.sensors.camera import DepthCamera
from softarm_env.sim import PhysicsClient
from softarm_env.world.ground_truth import geometric_distance
from softarm_env.world.motions import PersonConfig, ScenarioConfig
from softarm_env.world.people import People


def timed(fn, repeats):
    best = np.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeats", type=int, default=20)
    parser.add_argument(
        "--ground-truth-cells", type=int, default=2000, help="cells timed for the geometric check (scaled to the full grid)"
    )
    args = parser.parse_args()
    cfg = EnvConfig()
    kin = ArmKinematics(cfg.arm)
    grid = CSpaceGrid(kin.lower_limit_rad, kin.upper_limit_rad, np.asarray(cfg.perception.grid_resolution_rad))
    sim = PhysicsClient(0.001, 9.81, 50)
    arm = ArmBody(sim, cfg.arm, cfg.sim.lateral_friction)
    scenario = ScenarioConfig(
        people=(
            PersonConfig(
                parts=("hand", "forearm", "upper_arm", "head", "torso"),
                shoulder_m=(0.35, 0.75, 1.3),
                wrist_m=(0.35, 0.25, 0.5),
            ),
        )
    )
    people = People(sim, scenario, cfg.people.body_parts, cfg.people.layout, cfg.sim.lateral_friction)
    people.reset(np.random.default_rng(0))
    arm_q = np.array([1.2, 1.2, 1.4])
    arm.reset(arm_q)  # out of the person's way
    cells = grid.cells()
    sample = cells[np.random.default_rng(0).choice(len(cells), args.ground_truth_cells, replace=False)]
    t_gt, _ = timed(lambda: geometric_distance(arm, people.body_ids, sample, cfg.perception.margin_m + 1e-3), 1)
    t_gt_full = t_gt * grid.n_cells / len(sample)
    q = np.array([0.0, 0.6, 0.3])
    print(
        f"grid {grid.shape} = {grid.n_cells} cells, margin {cfg.perception.margin_m} m, "
        f"neighbourhood radius {cfg.perception.neighbourhood_radius_rad} rad"
    )
    print(
        f"{'frame':>8} {'build_s':>8} {'table_MB':>9} {'entries':>9} {'full_map_ms':>12} "
        f"{'d_min_full_ms':>14} {'near_query_ms':>14} {'online_ms':>10} {'geometric_ms':>13} {'geo/full':>9}"
    )
    for w, h in ((64, 48), (160, 120)):
        cam_cfg = replace(cfg.perception.cameras[0], width_px=w, height_px=h)
        cam = DepthCamera(sim, cam_cfg)
        t0 = time.perf_counter()
        table = build_table(kin, cam.model, grid, inflation_m(kin, cam.model, grid, cfg.perception.margin_m), progress=False)
        build_s = time.perf_counter() - t0
        cam.reset(np.random.default_rng(0))
        frame = cam.capture(people.body_ids, arm.body_id, arm_q).obstacle_m  # O_DM: the person seen
        cmap = CObstacleMap([table], cfg.perception.margin_m)
        cmap.set_frames([frame])
        t_full, full = timed(cmap.full_map, args.repeats)
        t_dmin, _ = timed(cmap.d_min_full, args.repeats)

        def cold_neighbourhood():  # a new frame each time, so no memo helps
            cmap.set_frames([frame])
            return cmap.neighbourhood(q, cfg.perception.neighbourhood_radius_rad)

        def cold_online_query():  # what the env does each step after a frame: q's cell, membership only
            cmap.set_frames([frame])
            return cmap.neighbourhood(q, cfg.perception.neighbourhood_radius_rad, snap=True, with_d_min=False)

        t_near, near = timed(cold_neighbourhood, args.repeats * 10)
        t_online, _ = timed(cold_online_query, args.repeats * 10)
        t_set, _ = timed(lambda: cmap.set_frames([frame]), args.repeats * 10)
        print(
            f"{w}x{h:<5} {build_s:>8.1f} {table.nbytes / 1e6:>9.1f} {table.n_entries:>9} {t_full * 1e3:>12.3f} "
            f"{t_dmin * 1e3:>14.3f} {t_near * 1e3:>14.4f} {(t_online - t_set) * 1e3:>10.4f} {t_gt_full * 1e3:>13.0f} "
            f"{t_gt_full / t_full:>9.0f}"
        )
        print(f"{'':>8} C-obstacle {full.sum()} cells; neighbourhood {len(near.cells)} cells")
    print(f"geometric check timed on {len(sample)} cells ({t_gt * 1e3:.0f} ms) and scaled to the grid")
    print("near_query: membership and d_min of the cells within the radius of q, on a fresh frame (no memo);")
    print(
        "online: the env's per-step query (q's cell's neighbourhood, membership only) on a fresh frame, "
        "less the frame's set-up"
    )
    t0 = time.perf_counter()
    for cam_cfg in cfg.perception.cameras:
        model = DepthCamera(sim, cam_cfg).model
        build_table(kin, model, grid, inflation_m(kin, model, grid, cfg.perception.margin_m), progress=False)
    print(f"first build of the default config's {len(cfg.perception.cameras)} depth tables: {time.perf_counter() - t0:.1f} s")
    print(f"reproduce: python {' '.join(sys.argv)}")
    sim.close()


if __name__ == "__main__":
    main()
