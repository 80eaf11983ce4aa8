"""The paper's 2-D C-space simulation (Section V, Figs. 7 and 8) on the package's own
controller code: a point of unit inertia in a 2-D C-space driven by the Arimoto PD plus a
C-force, an ellipse C-obstacle (static or moving) that the controller learns only every
`sample_period_s` as the grid cells it covers.

    python -m agents.cspace2d [--out results/cspace2d]   # table + PNG of the paths
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from softarm_env.config import CForceConfig, replace
from softarm_env.control import ArimotoController, CForce


@dataclass(frozen=True)
class Ellipse:
    """An axis-aligned ellipse C-obstacle whose centre moves at constant velocity (rad/s)."""

    centre0_rad: tuple[float, float] = (0.0, 0.0)
    velocity_rad_per_s: tuple[float, float] = (0.0, 0.0)
    semi_axes_rad: tuple[float, float] = (0.4, 0.25)

    def centre(self, t_s: float) -> np.ndarray:
        return np.asarray(self.centre0_rad) + t_s * np.asarray(self.velocity_rad_per_s)

    def level(self, q: np.ndarray, t_s: float) -> np.ndarray:
        """(q - c)^T A (q - c): <= 1 inside."""
        return np.sum(((np.asarray(q) - self.centre(t_s)) / np.asarray(self.semi_axes_rad)) ** 2, axis=-1)


@dataclass(frozen=True)
class Setup:
    start_rad: tuple[float, float] = (-1.5, 0.0)
    target_rad: tuple[float, float] = (1.5, 0.0)
    kp: float = 4.0
    kd: float = 4.0
    max_error_rad: float = 0.5
    cell_rad: float = 0.05
    extent_rad: float = 2.5
    dt_s: float = 0.01
    sample_period_s: float = 0.1
    duration_s: float = 15.0
    cforce: CForceConfig = field(default_factory=lambda: CForceConfig(
        influence_radius_rad=0.6, static_gain_nm_rad=2.0, velocity_gain_nms_per_rad=6.0,
        derivative_gain_s=0.2))


# Static ellipse on the path; a moving one crossing the path from above (Figs. 7, 8).
STATIC = Ellipse(centre0_rad=(0.0, 0.05))
MOVING = Ellipse(centre0_rad=(0.0, 3.0), velocity_rad_per_s=(0.0, -1.0))


@dataclass
class Result:
    path_rad: np.ndarray          # (T, 2)
    collided: bool
    reached: bool
    time_to_target_s: float       # inf if never within 0.05 rad
    min_level: float              # smallest (q - c)^T A (q - c) along the path (1 = touching)
    turning_rad: float            # total change of heading along the path (smoothness)


def simulate(variant: str, obstacle: Ellipse, setup: Setup = Setup()) -> Result:
    xs = np.arange(-setup.extent_rad, setup.extent_rad + 1e-9, setup.cell_rad)
    grid = np.stack(np.meshgrid(xs, xs, indexing="ij"), axis=-1).reshape(-1, 2)
    law = CForce(replace(setup.cforce, variant=variant), setup.sample_period_s, setup.cell_rad**2)
    pd = ArimotoController(np.full(2, setup.kp), np.full(2, setup.kd), max_error_rad=setup.max_error_rad)
    q, v = np.array(setup.start_rad, float), np.zeros(2)
    target = np.array(setup.target_rad, float)
    every = max(1, int(round(setup.sample_period_s / setup.dt_s)))
    force = np.zeros(2)
    path, levels, reached_at = [q.copy()], [], np.inf
    for k in range(int(round(setup.duration_s / setup.dt_s))):
        t = k * setup.dt_s
        if k % every == 0:  # the controller learns the obstacle only now
            force = law(q, v, grid[obstacle.level(grid, t) <= 1.0])
        v = v + (pd.torque(q, v, target) + force) * setup.dt_s
        q = q + v * setup.dt_s
        path.append(q.copy())
        levels.append(float(obstacle.level(q, t + setup.dt_s)))
        if reached_at == np.inf and np.linalg.norm(q - target) < 0.05:
            reached_at = t + setup.dt_s
    path = np.array(path)
    steps = np.diff(path, axis=0)
    moving = np.linalg.norm(steps, axis=1) > 1e-6
    heading = np.unwrap(np.arctan2(steps[moving, 1], steps[moving, 0]))
    return Result(path, bool(min(levels) <= 1.0), bool(np.linalg.norm(path[-1] - target) < 0.05),
                  float(reached_at), float(min(levels)), float(np.abs(np.diff(heading)).sum()))


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", type=Path, default=Path("results") / "cspace2d")
    parser.add_argument("--overwrite", action="store_true")
    args = parser.parse_args(argv)
    png = args.out / "cspace2d_paths.png"
    if png.exists() and not args.overwrite:
        raise SystemExit(f"refusing to overwrite {png}; pass --overwrite")
    variants = ("none", "static", "md", "pd", "cog")
    results = {(name, v): simulate(v, ob) for name, ob in (("static", STATIC), ("moving", MOVING)) for v in variants}
    print(f"{'ellipse':>8} {'C-force':>8} {'collided':>9} {'reached':>8} {'t_target_s':>10} {'min_level':>9} {'turning_rad':>11}")
    for (name, v), r in results.items():
        print(f"{name:>8} {v:>8} {str(r.collided):>9} {str(r.reached):>8} {r.time_to_target_s:>10.2f} "
              f"{r.min_level:>9.2f} {r.turning_rad:>11.2f}")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(12, 5))
    for ax, (name, ob) in zip(axes, (("static", STATIC), ("moving", MOVING))):
        for v in variants:
            r = results[(name, v)]
            ax.plot(r.path_rad[:, 0], r.path_rad[:, 1], label=f"{v}{' (hit)' if r.collided else ''}")
        for t in ((0.0,) if name == "static" else (2.0, 2.75, 3.5)):
            c = ob.centre(t)
            ang = np.linspace(0, 2 * np.pi, 100)
            ax.plot(c[0] + ob.semi_axes_rad[0] * np.cos(ang), c[1] + ob.semi_axes_rad[1] * np.sin(ang), "k--", lw=0.8)
        ax.set_title(f"{name} ellipse C-obstacle")
        ax.set_xlabel("q1 (rad)")
        ax.set_ylabel("q2 (rad)")
        ax.set_aspect("equal")
        ax.set_xlim(-2, 2)
        ax.set_ylim(-1.5, 1.5)
        ax.legend(fontsize=8)
    fig.tight_layout()
    args.out.mkdir(parents=True, exist_ok=True)
    fig.savefig(png, dpi=110)
    print(f"wrote {png}\nreproduce: python -m agents.cspace2d {' '.join(sys.argv[1:])}")


if __name__ == "__main__":
    main()
