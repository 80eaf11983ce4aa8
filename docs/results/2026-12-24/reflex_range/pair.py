"""The reflex-range measurement's pairing: each policy at residual_reflex_gain 1.0 minus 0.3 on
the same validation episodes, and the clone at 1.0 against the teacher at 0.3 (mean [95 % t]).

    python docs/results/2026-12-24/reflex_range/pair.py
"""

import csv
from pathlib import Path

import numpy as np
from scipy import stats

HERE = Path(__file__).parent
TEACHER, CLONE = "escape:0.5:0:0.05:1.0", "models/ppo_residual.zip"


def load(path: Path) -> dict:
    out: dict = {}
    for r in csv.DictReader(path.open()):
        out.setdefault(r["policy"], {})[(r["suite_scenario"].split(":")[0], r["seed"])] = r
    return out


def value(row: dict, metric: str) -> float:
    return float(row[metric] == "True") if metric == "success" else float(row[metric])


def interval(x: np.ndarray) -> str:
    m, h = x.mean(), stats.t.ppf(0.975, len(x) - 1) * x.std(ddof=1) / np.sqrt(len(x))
    return f"{m:+.3f} [{m - h:+.3f}, {m + h:+.3f}]"


low, high = load(HERE / "gain03" / "episodes.csv"), load(HERE / "gain10" / "episodes.csv")
pairs = [(f"{p} 1.0 - 0.3", high[p], low[p]) for p in (TEACHER, CLONE)] + [
    ("clone 1.0 - teacher 0.3", high[CLONE], low[TEACHER])
]
for name, a, b in pairs:
    keys = sorted(set(a) & set(b))
    for metric in ("success", "impulse_ns", "peak_force_n"):
        x = np.array([value(a[k], metric) - value(b[k], metric) for k in keys])
        print(f"{name}: {metric} over {len(keys)}: {interval(x)}")
