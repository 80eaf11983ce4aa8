"""The paper's 2-D C-space study (Section V, Figs. 7 and 8) on the package's own controller
code, as a sweep: a point of unit inertia in a 2-D C-space driven by the Arimoto PD plus a
C-force, an ellipse C-obstacle (static, or crossing the path) that the controller learns
only every `sample_period_s` as the lattice cells it covers.

    python -m agents.cspace2d [--out results/cspace2d]   # sweep table + PNG of example paths

Fair to every variant:
- the controller sees the obstacle wherever the collision test does: the cells come from a
  lattice over the ellipse itself (no finite grid the point could leave);
- only the *sensed obstacle* is held between sensing instants: the static C-force is
  recomputed from the present q at every control step, and the velocity term (MD, PD, COG:
  the obstacle's motion between two samples over the sample period) is held until the next
  sample.
Smoothness is the integral of the squared acceleration along the path (rad^2/s^3; lower is
smoother), next to the total turning of the heading.
"""

from __future__ import annotations

import argparse
import csv
import itertools
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from softarm_env.config import CForceConfig, replace
from softarm_env.control import ArimotoController, CForce

VARIANTS = ("none", "static", "md", "pd", "cog")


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

    def cells(self, t_s: float, cell_rad: float) -> np.ndarray:
        """Centres (K, 2) of the lattice cells (spacing cell_rad) inside the ellipse at t_s."""
        c, a = self.centre(t_s), np.asarray(self.semi_axes_rad)
        lo, hi = np.floor((c - a) / cell_rad), np.ceil((c + a) / cell_rad)
        axes = [np.arange(lo[i], hi[i] + 1) * cell_rad for i in range(2)]
        lattice = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 2)
        return lattice[self.level(lattice, t_s) <= 1.0]


@dataclass(frozen=True)
class Setup:
    start_rad: tuple[float, float] = (-1.5, 0.0)
    target_rad: tuple[float, float] = (1.5, 0.0)
    kp: float = 4.0
    kd: float = 4.0
    max_error_rad: float = 0.5
    cell_rad: float = 0.05
    dt_s: float = 0.01
    sample_period_s: float = 0.1
    duration_s: float = 15.0
    cforce: CForceConfig = field(
        default_factory=lambda: CForceConfig(
            influence_radius_rad=0.6, static_gain_nm_rad=2.0, velocity_gain_nms_per_rad=6.0, derivative_gain_s=0.2
        )
    )


# The figures' cases: a static ellipse on the path; one crossing the path from above.
STATIC = Ellipse(centre0_rad=(0.0, 0.05))
MOVING = Ellipse(centre0_rad=(0.0, 3.0), velocity_rad_per_s=(0.0, -1.0))
# The sweep: obstacle speed x the time it crosses the path x its size
SPEEDS_RAD_PER_S = (0.5, 1.0, 1.5, 2.0)
CROSSING_TIMES_S = (1.5, 2.0, 2.5, 3.0, 3.5)
SIZES_RAD = {"small": (0.25, 0.15), "medium": (0.4, 0.25), "large": (0.6, 0.4)}


@dataclass
class Result:
    path_rad: np.ndarray  # (T + 1, 2)
    force: np.ndarray  # (T, 2) C-force applied at each control step
    collided: bool
    reached: bool
    time_to_target_s: float  # inf if never within 0.05 rad
    min_level: float  # smallest (q - c)^T A (q - c) along the path (1 = touching)
    turning_rad: float  # total change of heading along the path
    squared_acceleration: float  # integral of |q''|^2 dt (rad^2 / s^3)


def simulate(variant: str, obstacle: Ellipse, setup: Setup = Setup()) -> Result:
    cfg = replace(setup.cforce, variant=variant)
    volume = setup.cell_rad**2
    law = CForce(cfg, setup.sample_period_s, volume)  # its velocity terms span one sample period
    pd = ArimotoController(np.full(2, setup.kp), np.full(2, setup.kd), max_error_rad=setup.max_error_rad)
    q, v = np.array(setup.start_rad, float), np.zeros(2)
    target = np.array(setup.target_rad, float)
    every = max(1, int(round(setup.sample_period_s / setup.dt_s)))
    cells, held_velocity_term = np.empty((0, 2)), np.zeros(2)
    path, forces, accelerations, levels, reached_at = [q.copy()], [], [], [], np.inf
    for k in range(int(round(setup.duration_s / setup.dt_s))):
        t = k * setup.dt_s
        static = None
        if k % every == 0:  # sensing: the controller learns the obstacle only now
            cells = obstacle.cells(t, setup.cell_rad)
            static = law.static_part(q, cells)
            held_velocity_term = law(q, v, cells) - static
        force = (law.static_part(q, cells) if static is None else static) + held_velocity_term
        a = pd.torque(q, v, target) + force
        v = v + a * setup.dt_s
        q = q + v * setup.dt_s
        path.append(q.copy())
        forces.append(force)
        accelerations.append(a)
        levels.append(float(obstacle.level(q, t + setup.dt_s)))
        if reached_at == np.inf and np.linalg.norm(q - target) < 0.05:
            reached_at = t + setup.dt_s
    path = np.array(path)
    steps = np.diff(path, axis=0)
    moving = np.linalg.norm(steps, axis=1) > 1e-6
    heading = np.unwrap(np.arctan2(steps[moving, 1], steps[moving, 0]))
    return Result(
        path,
        np.array(forces),
        bool(min(levels) <= 1.0),
        bool(np.linalg.norm(path[-1] - target) < 0.05),
        float(reached_at),
        float(min(levels)),
        float(np.abs(np.diff(heading)).sum()),
        float(np.sum(np.square(accelerations)) * setup.dt_s),
    )


def crossing(speed: float, crossing_time_s: float, semi_axes: tuple[float, float]) -> Ellipse:
    """An ellipse moving down across the path that its centre crosses at x = 0, t = crossing_time_s."""
    return Ellipse(centre0_rad=(0.0, speed * crossing_time_s), velocity_rad_per_s=(0.0, -speed), semi_axes_rad=semi_axes)


def sweep(setup: Setup = Setup()) -> list[dict]:
    """One row per (case, variant): the moving cases of the sweep and a static one per size."""
    rows = []
    cases = [("static", 0.0, np.nan, size) for size in SIZES_RAD]
    cases += [("moving", s, tc, size) for s, tc, size in itertools.product(SPEEDS_RAD_PER_S, CROSSING_TIMES_S, SIZES_RAD)]
    for kind, speed, tc, size in cases:
        ob = Ellipse((0.0, 0.05), (0.0, 0.0), SIZES_RAD[size]) if kind == "static" else crossing(speed, tc, SIZES_RAD[size])
        for variant in VARIANTS:
            r = simulate(variant, ob, setup)
            rows.append(
                {
                    "obstacle": kind,
                    "speed_rad_per_s": speed,
                    "crossing_time_s": tc,
                    "size": size,
                    "variant": variant,
                    "collided": r.collided,
                    "reached": r.reached,
                    "time_to_target_s": r.time_to_target_s,
                    "squared_acceleration": r.squared_acceleration,
                    "turning_rad": r.turning_rad,
                    "min_level": r.min_level,
                }
            )
    return rows


TIME_TIE_S = 0.015  # times to target closer than this count as a tie
ACCELERATION_TIE = 0.02  # squared-acceleration integrals within 2 % count as a tie


def claims(rows: list[dict]) -> dict[str, tuple[int, int, int]]:
    """The paper's two claims over the moving cases where both MD and PD avoid and reach:
    (cases where the claim holds, ties, cases compared)."""
    by_case: dict[tuple, dict[str, dict]] = {}
    for r in rows:
        if r["obstacle"] == "moving":
            by_case.setdefault((r["speed_rad_per_s"], r["crossing_time_s"], r["size"]), {})[r["variant"]] = r
    both = [c for c in by_case.values() if all(not c[v]["collided"] and c[v]["reached"] for v in ("md", "pd"))]
    dt = [c["md"]["time_to_target_s"] - c["pd"]["time_to_target_s"] for c in both]
    da = [
        (c["pd"]["squared_acceleration"] - c["md"]["squared_acceleration"])
        / max(c["pd"]["squared_acceleration"], c["md"]["squared_acceleration"], 1e-12)
        for c in both
    ]
    return {
        "PD reaches the target sooner than MD": (
            sum(x > TIME_TIE_S for x in dt),
            sum(abs(x) <= TIME_TIE_S for x in dt),
            len(both),
        ),
        "MD moves more smoothly than PD": (
            sum(x > ACCELERATION_TIE for x in da),
            sum(abs(x) <= ACCELERATION_TIE for x in da),
            len(both),
        ),
    }


def summary_table(rows: list[dict]) -> str:
    """Markdown: per obstacle kind and variant, the share of cases avoided (no collision)
    and reached, and the median time to target and squared acceleration over avoided cases."""
    lines = [
        "| obstacle | C-force | cases | avoided | avoided and reached | median time to target (s) | "
        "median integral of squared acceleration (rad²/s³) |",
        "|---|---|---|---|---|---|---|",
    ]
    for kind in ("static", "moving"):
        for variant in VARIANTS:
            sel = [r for r in rows if r["obstacle"] == kind and r["variant"] == variant]
            ok = [r for r in sel if not r["collided"]]
            good = [r for r in ok if r["reached"]]
            t = np.median([r["time_to_target_s"] for r in good]) if good else np.nan
            a = np.median([r["squared_acceleration"] for r in ok]) if ok else np.nan
            lines.append(
                f"| {kind} | {variant} | {len(sel)} | {len(ok) / len(sel):.2f} | {len(good) / len(sel):.2f} | "
                f"{t:.2f} | {a:.2f} |"
            )
    return "\n".join(lines)


def plot_paths(path: Path, setup: Setup = Setup()) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(12, 5))
    for ax, (name, ob) in zip(axes, (("static", STATIC), ("moving", MOVING))):
        for v in VARIANTS:
            r = simulate(v, ob, setup)
            ax.plot(r.path_rad[:, 0], r.path_rad[:, 1], label=f"{v}{' (hit)' if r.collided else ''}")
        for t in (0.0,) if name == "static" else (2.0, 2.75, 3.5):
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
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv: list[str] | None = None) -> list[dict]:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", type=Path, default=Path("results") / "cspace2d")
    parser.add_argument("--overwrite", action="store_true")
    args = parser.parse_args(argv)
    outputs = [args.out / n for n in ("cspace2d_paths.png", "cspace2d_sweep.csv", "cspace2d_sweep.md")]
    existing = [str(p) for p in outputs if p.exists()]
    if existing and not args.overwrite:
        raise SystemExit(f"refusing to overwrite {', '.join(existing)}; pass --overwrite")
    args.out.mkdir(parents=True, exist_ok=True)
    rows = sweep()
    with outputs[1].open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    found = claims(rows)
    md = (
        summary_table(rows)
        + "\n\n"
        + "\n".join(
            f"- {claim}: holds in {held} of {n} moving cases where both avoid and reach ({held / max(n, 1):.0%}), "
            f"ties in {ties}, the opposite in {n - held - ties}"
            for claim, (held, ties, n) in found.items()
        )
    )
    n_moving = len(SPEEDS_RAD_PER_S) * len(CROSSING_TIMES_S) * len(SIZES_RAD)
    header = (
        f"Sweep: {n_moving} moving cases (speeds {SPEEDS_RAD_PER_S} rad/s x crossing times "
        f"{CROSSING_TIMES_S} s x sizes {list(SIZES_RAD)}) and a static ellipse of each size.\n\n"
    )
    outputs[2].write_text(header + md + "\n")
    plot_paths(outputs[0])
    print(header + md)
    print(f"wrote {', '.join(map(str, outputs))}\nreproduce: python -m agents.cspace2d {' '.join(sys.argv[1:])}")
    return rows


if __name__ == "__main__":
    main()
