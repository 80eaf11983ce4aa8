"""One episode runner, one summary and one paired comparison for every evaluation of the
package: the training callback, the held-out suite, the paper's runs, the rollout, the
video and the headroom measurement all run episodes through `run_episode`.

    rows = run_episodes(policy, env, seeds)             # policy: SB3 predict() protocol
    summarise(rows)                                     # metric -> (mean, 95 % half-width)
    paired_differences(rows_policy, rows_baseline)      # metric -> Paired (same seeds)

The suite's episodes (`cases`) come in two disjoint splits: "validation" (model selection
during training) and "test" (the held-out suite of the final tables).

Intervals are Student t intervals: over episodes for a policy's mean, and over the
per-episode differences (policy - baseline, the same seed and scenario) for a paired
comparison. Time to target is over successful episodes (for a paired difference: the
episodes both policies finished).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from typing import Any, Literal

import gymnasium as gym
import numpy as np
from scipy import stats
from tqdm import tqdm

from softarm_env.config import EnvConfig, config_to_dict, merge

# a per-step hook: called with (env, observation, info) after the reset and after every step
Hook = Callable[[gym.Env, Any, dict], None]

# the metrics a summary reports, in table order (time to target: successful episodes only)
METRICS = ("success", "time_to_target_s", "peak_force_n", "impulse_ns", "violation", "cost", "contact", "steps")
# the metrics of a paired comparison
PAIRED_METRICS = ("success", "impulse_ns", "peak_force_n", "time_to_target_s")
LABELS = {
    "success": "success rate",
    "time_to_target_s": "time to target (s)",
    "peak_force_n": "peak force (N)",
    "impulse_ns": "impulse (N s)",
    "violation": "episodes with a force-limit violation",
    "cost": "cost",
    "contact": "episodes with contact",
    "steps": "steps",
}
CONFIDENCE = 0.95


# ---------------------------------------------------------------------------- one episode
def run_episode(
    policy: Any,
    env: gym.Env,
    seed: int,
    hook: Hook | None = None,
    options: dict | None = None,
    deterministic: bool = True,
) -> dict:
    """One episode of `policy` (SB3 predict(obs, state, episode_start, deterministic); a
    recurrent policy's state is carried) on `env` from reset(seed); the env is left at
    the episode's end. Returns the episode's row (see `episode_row`)."""
    obs, info = env.reset(seed=seed, options=options)
    scenario = info.get("scenario", "")
    if hook is not None:
        hook(env, obs, info)
    state, start = None, np.ones((1,), dtype=bool)
    decisions, ret, impulse, peak, cost = 0, 0.0, 0.0, 0.0, 0.0
    while True:
        action, state = policy.predict(obs, state=state, episode_start=start, deterministic=deterministic)
        start = np.zeros((1,), dtype=bool)
        obs, reward, terminated, truncated, info = env.step(action)
        decisions += 1
        ret += float(reward)
        impulse += info["impulse_ns"]
        peak = max(peak, info["peak_contact_force_n"])
        cost += info["cost"]
        if hook is not None:
            hook(env, obs, info)
        if terminated or truncated:
            break
    base = env.unwrapped
    steps = base.elapsed_steps  # control steps (a decision holds controller.decision_steps of them)
    success = bool(info["is_success"])
    return {
        "seed": int(seed),
        "scenario": scenario,
        "success": success,
        "steps": steps,
        "decisions": decisions,
        "time_s": steps * base.control_dt_s,
        "time_to_target_s": steps * base.control_dt_s if success else math.nan,
        "impulse_ns": impulse,
        "peak_force_n": peak,
        "cost": cost,
        "violation": cost > 0,
        "contact": peak > 0.0,
        "episode_return": ret,
        "final_distance_rad": float(info["distance_to_target_rad"]),
        "end": "success" if success else info.get("truncation_reason", "terminated"),
        "withdrawals": int(info.get("people_withdrawals", 0)),
    }


def run_episodes(
    policy: Any, env: gym.Env, seeds: Iterable[int], hook: Hook | None = None, progress: str | None = None
) -> list[dict]:
    """run_episode for each seed in turn (a tqdm bar titled `progress`, if given)."""
    seeds = list(seeds)
    it = tqdm(seeds, desc=progress, leave=False) if progress else seeds
    return [run_episode(policy, env, s, hook) for s in it]


# ---------------------------------------------------------------------------- the suite's episodes
NAMED = (
    "static_hand",
    "hand_approach_slow",
    "hand_approach_fast",
    "person_pass_through",
    "reach_and_retreat",
    "random_waypoints",
    "hand_clamp",
)
Split = Literal["validation", "test"]
# first seed of the random-distribution episodes and of the named scenarios' episodes, per split
# (training draws its episodes from seeds below 1,000,000: SB3 seeds env i with seed + i)
SPLIT_SEEDS: dict[str, tuple[int, int]] = {"validation": (1_000_000, 1_500_000), "test": (2_000_000, 3_000_000)}
NAMED_STRIDE = 100  # seeds per named scenario
MAX_RANDOM_EPISODES = 500_000  # random seeds per split before they would reach the named ones
EPISODE_S = 8.0


@dataclass(frozen=True, order=True)
class Case:
    scenario: str  # "random" or a named scenario
    seed: int


def cases(
    split: Split = "test",
    random_episodes: int = 40,
    per_named: int = 3,
    named: Sequence[str] = NAMED,
    first_random: int = 0,
    first_named: int = 0,
) -> list[Case]:
    """The suite's episodes of a split: random_episodes of the training distribution, then
    per_named of each named scenario (seeds of the two splits never meet), from the
    first_random-th random episode and the first_named-th of each named scenario (0: the
    suite's own; later ones are episodes the suite has not run)."""
    if split not in SPLIT_SEEDS:
        raise ValueError(f"split {split!r} is not one of {list(SPLIT_SEEDS)}")
    if not (0 <= first_random and 0 <= random_episodes and first_random + random_episodes <= MAX_RANDOM_EPISODES):
        raise ValueError(
            f"random episodes {first_random} to {first_random + random_episodes} are out of range; "
            f"allowed 0 to {MAX_RANDOM_EPISODES}"
        )
    if not (0 <= first_named and 0 <= per_named and first_named + per_named <= NAMED_STRIDE):
        raise ValueError(
            f"named episodes {first_named} to {first_named + per_named} are out of range; allowed 0 to {NAMED_STRIDE}"
        )
    random0, named0 = SPLIT_SEEDS[split]
    out = [Case("random", random0 + first_random + i) for i in range(random_episodes)]
    out += [Case(name, named0 + NAMED_STRIDE * k + first_named + j) for k, name in enumerate(named) for j in range(per_named)]
    return out


def scenario_config(env_cfg: EnvConfig | dict, scenario: str, episode_s: float = EPISODE_S) -> dict:
    """The env config of a suite episode: `env_cfg` with people.scenario and the time limit set."""
    base = env_cfg if isinstance(env_cfg, dict) else config_to_dict(env_cfg)
    return merge(base, {"people": {"scenario": scenario}, "task": {"time_limit_s": episode_s}})


def evaluate(
    policy: Any,
    env_cfg: EnvConfig,
    suite_cases: Sequence[Case],
    name: str = "",
    episode_s: float = EPISODE_S,
    hook: Hook | None = None,
    after: Callable[[gym.Env, dict], None] | None = None,
    progress: bool = True,
) -> list[dict]:
    """One row per case, in the order given: `policy` on the case's scenario and seed
    (episodes of episode_s). Rows carry `suite_scenario` ("random:<kind drawn>" or the
    named scenario). `after(env, row)`, if given, runs at each episode's end, before the
    next reset (e.g. to classify the final state; it may add keys to the row)."""
    rows: list[dict | None] = [None] * len(suite_cases)
    by_scenario: dict[str, list[int]] = {}
    for i, case in enumerate(suite_cases):
        by_scenario.setdefault(case.scenario, []).append(i)
    with tqdm(total=len(suite_cases), desc=f"episodes {name}".strip(), disable=not progress) as bar:
        for scenario, index in by_scenario.items():
            env = gym.make("SoftArmHRC-v0", config=scenario_config(env_cfg, scenario, episode_s))
            try:
                for i in index:
                    row = run_episode(policy, env, suite_cases[i].seed, hook)
                    row["suite_scenario"] = scenario if scenario != "random" else f"random:{row['scenario']}"
                    if after is not None:
                        after(env, row)
                    rows[i] = row
                    bar.update(1)
            finally:
                env.close()
    return rows  # type: ignore[return-value]


# ---------------------------------------------------------------------------- summaries
def _values(rows: Sequence[dict], metric: str) -> np.ndarray:
    x = np.array([float(r[metric]) for r in rows], dtype=float)
    return x[np.isfinite(x)]


def t_interval(x: np.ndarray, confidence: float = CONFIDENCE) -> tuple[float, float]:
    """(mean, half-width) of the Student t interval of the mean of x (NaN half-width for
    fewer than 2 values; 0 if they are all equal)."""
    x = np.asarray(x, dtype=float)
    if len(x) == 0:
        return math.nan, math.nan
    if len(x) < 2:
        return float(x.mean()), math.nan
    half = stats.t.ppf(0.5 + confidence / 2, len(x) - 1) * x.std(ddof=1) / math.sqrt(len(x))
    return float(x.mean()), float(half)


def summarise(rows: Sequence[dict]) -> dict[str, tuple[float, float]]:
    """metric -> (mean, 95 % t half-width) over the episodes (time to target: successes)."""
    if not rows:
        raise ValueError("no episodes to summarise")
    return {m: t_interval(_values(rows, m)) for m in METRICS}


def means(rows: Sequence[dict]) -> dict[str, float]:
    """metric -> mean over the episodes, plus the episode count."""
    return {"episodes": len(rows), **{m: mean for m, (mean, _) in summarise(rows).items()}}


@dataclass(frozen=True)
class Paired:
    """A paired difference (policy - baseline) over n episodes: mean, 95 % t interval."""

    n: int
    mean: float
    low: float
    high: float

    def excludes_zero(self) -> bool:
        return self.n > 1 and (self.low > 0 or self.high < 0)


def case_of(row: dict) -> Case:
    """The suite case a row of `evaluate` ran (its scenario "random" or a named one, and seed)."""
    return Case(row.get("suite_scenario", row.get("scenario", "")).split(":")[0], row["seed"])


def _key(row: dict) -> Case:
    return case_of(row)


def paired_differences(rows: Sequence[dict], baseline_rows: Sequence[dict]) -> dict[str, Paired]:
    """metric -> Paired, over the episodes both ran (matched on scenario and seed); time to
    target over the episodes both finished. A row set with episodes the other lacks, or
    the same episode twice, is refused."""
    base = {_key(r): r for r in baseline_rows}
    mine = {_key(r): r for r in rows}
    if len(base) != len(baseline_rows) or len(mine) != len(rows):
        raise ValueError("an episode (scenario, seed) appears twice; a paired comparison needs each once")
    if base.keys() != mine.keys():
        missing = sorted(set(base) ^ set(mine))[:5]
        raise ValueError(f"the policies ran different episodes (e.g. {missing}); pair them on the same seeds")
    out = {}
    for m in PAIRED_METRICS:
        d = np.array([float(mine[k][m]) - float(base[k][m]) for k in base], dtype=float)
        d = d[np.isfinite(d)]
        mean, half = t_interval(d)
        out[m] = Paired(len(d), mean, mean - half, mean + half)
    return out


def paired_table(results: dict[str, Sequence[dict]], baseline: str) -> str:
    """Markdown: per policy, the paired difference (policy - baseline) of each paired
    metric, mean [95 % t interval], over the same episodes."""
    if baseline not in results:
        raise ValueError(f"baseline {baseline!r} is not one of the policies {list(results)}")
    header = ["policy", "episodes"] + [f"Δ {LABELS[m]}" for m in PAIRED_METRICS]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for name, rows in results.items():
        if name == baseline:
            continue
        p = paired_differences(rows, results[baseline])
        cells = [f"{p[m].mean:+.3f} [{p[m].low:+.3f}, {p[m].high:+.3f}]" for m in PAIRED_METRICS]
        lines.append(f"| {name} | {len(rows)} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def summary_table(results: dict[str, Sequence[dict]], metrics: Sequence[str] = METRICS[:7]) -> str:
    """Markdown: per policy, each metric's mean ± 95 % t half-width over episodes."""
    header = ["policy", "episodes"] + [LABELS[m] for m in metrics]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for name, rows in results.items():
        s = summarise(rows)
        lines.append(f"| {name} | {len(rows)} | " + " | ".join(f"{s[m][0]:.3f} ± {s[m][1]:.3f}" for m in metrics) + " |")
    return "\n".join(lines)
